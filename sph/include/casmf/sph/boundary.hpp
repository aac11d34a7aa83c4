// Particles of a scene: bodies filled on a lattice, dummy layers for prescribed temperatures,
// mirrored virtual particles for zero-flux, flux and Robin faces (section 4.5 of the paper, T-a
// to T-c), and the face heat sources.
#pragma once
#include <vector>

#include "casmf/sph/heat.hpp"
#include "casmf/sph/particles.hpp"
#include "casmf/sph/scene.hpp"

namespace casmf::sph {

struct BuiltParticles {
  Particles<2> P;
  std::vector<HeatSource> sources;
  std::size_t n_dummy = 0, n_mirror = 0;
};

// Real particles first (bodies in order), then dummies, then mirrors. Temperatures are set to
// the initial field (real) or the prescribed values (dummy), in K.
BuiltParticles build_particles(const Scene& s);

// The initial temperature (degC) at a point, from the scene's initial block.
double initial_T_C(const Scene& s, double x, double y);

}  // namespace casmf::sph
