// The solid's extra particles and initial fields (internal to casmf_sph; solid_setup.cpp).
#pragma once
#include <memory>
#include <vector>

#include "casmf/sph/mechanics.hpp"

namespace casmf::sph {

// Adds the driven rings, walls and load layers to P (kind dummy) with their modes, normals,
// loaded flags, partners (the nearest body particle) and bodies; body holds the body of every
// particle on return.
void add_solid_particles(Particles<2>& P, MechFields& F, std::vector<int>& body, const Scene& s,
                         const MechanicalSpec& spec);
// Mass, density, velocity (driven gradients included), suction, stress and CASM-F state of
// every particle.
// Every law's initial state and suction through the SolidMaterial interface (laws: by the
// scene's material index).
void initial_solid_fields(const Particles<2>& P, MechFields& F, const std::vector<int>& body,
                          const Scene& s, const MechanicalSpec& spec,
                          const std::vector<std::unique_ptr<SolidMaterial>>& laws);

}  // namespace casmf::sph
