// The infinite thawing-slope strips (data/scenes/infinite_slope_*.json) against the closed form
// of McRoberts and Morgenstern (docs/thaw-mechanism.md sections 4 and 15): the closed form's
// parameters from the scene itself, and the outcome of a finished run from its summary.json
// (coupled.quasi_static: a macro step whose relaxation did not settle is a loss of equilibrium).
#pragma once
#include <string>

#include "casmf/sph/scene.hpp"

namespace casmf::sph::verification {

struct InfiniteSlope {
  double gamma_sat = 0, gamma_buoyant = 0;  // rho |g| and gamma_sat - gamma_w (N/m^3)
  double tan_phi = 0;                       // M / sqrt(3): the cone in steady simple shear
  double tan_beta = 0;                      // g_x / -g_y of the tilted gravity
  double cv = 0, alpha = 0;                 // m^2/s (with the water's storage n/Kl), m/s^0.5
  double R() const;
  double fs() const;            // fs_thawing_slope of the above
  double tan_beta_fs1() const;  // transition_tan_beta: FS = 1
};

// From the scene's first thaw-elastic material (rho, mv, M), the water (k, Kl, porosity,
// gamma_w) and the tilted gravity. Throws std::invalid_argument when the scene is not a
// strip: no periodic x, the head not along gravity, no thaw-elastic material with M.
InfiniteSlope infinite_slope_closed_form(const Scene& s, double alpha);

// The time at which the thawed layer X = alpha sqrt(t) reaches the kernel support 2h: a
// thinner thawed layer lies within one kernel of the frozen ground, which holds it through the
// pair forces, so the SPH resolves its loss of equilibrium from then on (section 15).
double resolved_layer_time(const Scene& s, double alpha);

struct InfiniteSlopeOutcome {
  long unsettled = 0;              // macro steps whose relaxation did not settle
  double first_unsettled_s = NAN;  // the end of the first one (NaN: none)
  double end_s = 0;                // simulated time (the scene's end)
  bool lost() const { return unsettled > 0; }
};

// summary.json of the run in run_dir. Throws std::runtime_error when it is missing or has no
// coupled.quasi_static block.
InfiniteSlopeOutcome read_infinite_slope_run(const std::string& run_dir);

struct InfiniteSlopeCheck {
  InfiniteSlope cf;
  InfiniteSlopeOutcome run;
  double t_resolved = 0;  // resolved_layer_time
  double deadline = 0;    // FS < 1: t_resolved plus two macro steps
  bool expect_stable = false;
  bool ok = false;  // FS > 1: no unsettled step; FS < 1: the first one by the deadline
};

InfiniteSlopeCheck check_infinite_slope(const Scene& s, const std::string& run_dir, double alpha);

}  // namespace casmf::sph::verification
