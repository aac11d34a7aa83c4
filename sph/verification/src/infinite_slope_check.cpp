// The infinite thawing-slope checks (infinite_slope_check.hpp; docs/thaw-mechanism.md 15).
#include "casmf/sph/verification/infinite_slope_check.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/verification/thaw_closed_forms.hpp"

namespace casmf::sph::verification {

double InfiniteSlope::R() const {
  return thaw_consolidation_ratio(alpha, cv);
}

double InfiniteSlope::fs() const {
  return fs_thawing_slope(gamma_buoyant, gamma_sat, tan_phi, tan_beta, R());
}

double InfiniteSlope::tan_beta_fs1() const {
  return transition_tan_beta(gamma_buoyant, gamma_sat, tan_phi, R());
}

InfiniteSlope infinite_slope_closed_form(const Scene& s, double alpha) {
  if (!s.mechanical || !s.hydraulic)
    throw std::invalid_argument("infinite slope: the scene needs mechanics and pore water");
  if (!(s.periodic_L > 0.0))
    throw std::invalid_argument("infinite slope: expected a scene periodic in x");
  const HydraulicSpec& h = *s.hydraulic;
  if (!h.head_along_gravity)
    throw std::invalid_argument("infinite slope: expected hydraulic.elevation_head \"gravity\"");
  const auto& mats = s.mechanical->materials;
  std::size_t k = 0;
  while (k < mats.size() && mats[k].type != MechMaterialSpec::Type::thaw_elastic) ++k;
  if (k == mats.size() || std::isnan(mats[k].M_thawed))
    throw std::invalid_argument("infinite slope: expected a thaw-elastic material with M");
  const MechMaterialSpec& m = mats[k];
  const auto& g = s.mechanical->gravity;
  if (!(g[1] < 0.0 && g[0] >= 0.0))
    throw std::invalid_argument("infinite slope: expected gravity (g sin beta, -g cos beta)");
  InfiniteSlope c;
  c.gamma_sat = m.rho * std::hypot(g[0], g[1]);
  c.gamma_buoyant = c.gamma_sat - h.gamma_w();
  c.tan_phi = tan_phi_simple_shear(m.M_thawed);
  c.tan_beta = g[0] / -g[1];
  const double storage = h.Kl > 0.0 ? s.materials[k].porosity / h.Kl : 0.0;
  c.cv = consolidation_coefficient(h.materials[k].k_unfrozen, m.mv_thawed, h.gamma_w(), storage);
  c.alpha = alpha;
  return c;
}

double resolved_layer_time(const Scene& s, double alpha) {
  const double X = 2.0 * s.h_ratio * s.dx;
  return (X / alpha) * (X / alpha);
}

InfiniteSlopeOutcome read_infinite_slope_run(const std::string& run_dir) {
  const std::string path = run_dir + "/summary.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("infinite slope: cannot open " + path);
  const nlohmann::json j = nlohmann::json::parse(in);
  if (!j.contains("coupled") || !j.at("coupled").contains("quasi_static"))
    throw std::runtime_error(path + ": no coupled.quasi_static (expected a quasi-static run)");
  const auto& q = j.at("coupled").at("quasi_static");
  InfiniteSlopeOutcome o;
  o.unsettled = q.at("unsettled_macro_steps").get<long>();
  const auto& f = q.at("first_unsettled_s");
  o.first_unsettled_s = f.is_number() ? f.get<double>() : NAN;
  if (j.contains("simulated_time_s") && j.at("simulated_time_s").is_number())
    o.end_s = j.at("simulated_time_s").get<double>();
  return o;
}

InfiniteSlopeCheck check_infinite_slope(const Scene& s, const std::string& run_dir, double alpha) {
  InfiniteSlopeCheck c;
  c.cf = infinite_slope_closed_form(s, alpha);
  c.run = read_infinite_slope_run(run_dir);
  c.t_resolved = resolved_layer_time(s, alpha);
  c.deadline = c.t_resolved + 2.0 * s.coupling->dt_h_max;
  c.expect_stable = c.cf.fs() > 1.0;
  c.ok = c.expect_stable ? !c.run.lost() : (c.run.lost() && c.run.first_unsettled_s <= c.deadline);
  return c;
}

}  // namespace casmf::sph::verification
