// The coupled thermo-hydro-mechanical time integration (design/sph-thm.md section 5): scene keys
// of the "coupling" object and the double-scale clock. A macro step advances temperature and
// pore pressure by dt_h; inside it the mechanics takes N_m leap-frog steps of dt_m (the solid
// CFL step unless given) with the thermal field interpolated across the macro step and pl held.
// S = dt_h / (N_m dt_m) is the time scaling of the quasi-static mechanics (S <= 1: real time,
// the sub-step count grows to ceil(dt_h / dt_m)); every time a user sees is the macro clock.
#pragma once
#include <cmath>
#include <memory>
#include <optional>
#include <string>

namespace casmf {
class JsonReader;
}

namespace casmf::sph {

struct ConsolidationReferenceSpec {
  std::string type;          // terzaghi | thermoelastic_consolidation
  std::string profile;       // the profile (outputs.profiles) compared with the closed form
  double scale_pl_Pa = 1.0;  // error scales (default: the surcharge)
  double scale_u_m = 1.0;    // default: the final settlement
  double scale_T_K = 1.0;    // default: the temperature step
};

struct CouplingSpec {
  double dt_h_max = INFINITY;  // s, cap on the macro step
  int mech_steps = 1;          // N_m, mechanical steps per macro step
  double dt_m = 0.0;           // s; 0: the solid CFL step
  double scale_max = 1.0;      // largest time scaling S (1: the mechanics runs in real time)
  double geometry_refresh_over_dx = 0.1;  // heat/water neighbours rebuilt after this motion
  std::optional<ConsolidationReferenceSpec> reference;
};

// Reads r["coupling"] (absent: real time, one mechanical step per macro step).
std::shared_ptr<const CouplingSpec> read_coupling(const JsonReader& r);

}  // namespace casmf::sph
