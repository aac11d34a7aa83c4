// Backward-Euler heat step in the enthalpy form,
//   (e_i(T_i^{n+1}) - e_i(T_i^n)) / dt = R_i(T^{n+1}),
// R the heat kernel's energy rate (heat.hpp) with conductivities and the advective coefficient
// lagged at T^n, so that R is linear in T and every pair term, the first-order correction, the
// advection, mirrors and Robin faces go into one sparse matrix. The latent heat sits in e(T),
// so the step conserves energy whatever its size; Newton on T with the apparent capacity
// C_app = de/dT as the Jacobian's diagonal and a backtracking line search on |F| handles the
// freezing curve's steep capacity. A step whose Newton iteration fails is split in two halves
// (implicit_heat_advance), down to 1/256 of the request, and then the run stops with a message.
#pragma once
#include <string>
#include <vector>

#include "casmf/sph/heat.hpp"
#include "casmf/sph/neighbours.hpp"
#include "casmf/sph/particles.hpp"
#include "casmf/sph/sparse_solve.hpp"

namespace casmf::sph {

struct ImplicitHeatOptions {
  double newton_tol_K = 1e-6;  // converged when the full Newton correction is below this
  int max_iterations = 30;
  double linear_tolerance = 1e-10;
  // BiCGSTAB with ILU(0), factorised at a step's first Newton iteration and kept for the later
  // ones; or with the diagonal
  LinearSolver linear_solver = LinearSolver::bicgstab_ilu0;
};

// Kept from step to step: the system's pattern (rebuilt when the neighbours change) and the
// preconditioner.
struct ImplicitHeatWorkspace {
  PairSystem system;
  std::vector<std::int32_t> cols;  // per pair, the unknown it couples to, or -1
};

struct ImplicitHeatCounters {
  long steps = 0, newton_iterations = 0, newton_max = 0, line_search_cuts = 0, splits = 0;
  LinearCounters linear;
  std::string last_failure;  // why the last failed step failed (for the final message)
};

// One step of dt from the current P.T (properties() called at T^n). Returns false and leaves
// P.T at T^n if Newton did not converge; on success P.T holds T^{n+1} (properties() not called).
bool implicit_heat_step(Particles<2>& P, const NeighbourList& L, const PairGeometry<2>& G,
                        HeatKernel<2>& H, double dt, const ImplicitHeatOptions& o,
                        ImplicitHeatCounters& c, ImplicitHeatWorkspace& w);

// Advances by dt, halving a failed step; properties() is called at the end.
void implicit_heat_advance(Particles<2>& P, const NeighbourList& L, const PairGeometry<2>& G,
                           HeatKernel<2>& H, double dt, const ImplicitHeatOptions& o,
                           ImplicitHeatCounters& c, ImplicitHeatWorkspace& w);

}  // namespace casmf::sph
