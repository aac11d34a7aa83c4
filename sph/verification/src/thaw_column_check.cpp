// The thaw-consolidation column checks (thaw_column_check.hpp; docs/thaw-mechanism.md 13.4).
#include "casmf/sph/verification/thaw_column_check.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "casmf/sph/mechanics.hpp"

namespace casmf::sph::verification {

namespace {

int thaw_material(const Scene& s) {
  if (!s.mechanical || !s.hydraulic)
    throw std::invalid_argument("thaw column: the scene needs mechanics and pore water");
  for (std::size_t k = 0; k < s.mechanical->materials.size(); ++k)
    if (s.mechanical->materials[k].type == MechMaterialSpec::Type::thaw_elastic) return int(k);
  throw std::invalid_argument("thaw column: the scene has no thaw-elastic material");
}

}  // namespace

ThawConsolidation thaw_column_closed_form(const Scene& s, double alpha) {
  const int k = thaw_material(s);
  const MechMaterialSpec& m = s.mechanical->materials[std::size_t(k)];
  const HydraulicSpec& h = *s.hydraulic;
  if (h.elevation_head)
    throw std::invalid_argument("thaw column: expected hydraulic.elevation_head false");
  const double storage = h.Kl > 0.0 ? s.materials[std::size_t(k)].porosity / h.Kl : 0.0;
  ThawConsolidation cf;
  cf.alpha = alpha;
  cf.mv = m.mv_thawed;
  cf.sigma0 = m.sigma0_thaw;
  cf.gamma_buoyant = m.rho * std::hypot(s.mechanical->gravity[0], s.mechanical->gravity[1]);
  cf.cv = consolidation_coefficient(h.materials[std::size_t(k)].k_unfrozen, m.mv_thawed,
                                    h.gamma_w(), storage);
  return cf;
}

ThawColumnGeometry thaw_column_geometry(const Scene& s, double T_front_C) {
  if (s.bodies.empty()) throw std::invalid_argument("thaw column: the scene has no body");
  const auto& r = s.bodies[0].box;
  ThawColumnGeometry g;
  g.y_surface = r[3];
  g.T_front_C = T_front_C;
  g.dx = s.dx;
  return g;
}

bool ThawColumnCheck::ok() const {
  if (snapshots.empty() || !transfer_ok) return false;
  for (const auto& r : snapshots)
    if (!r.ok()) return false;
  return true;
}

ThawColumnCheck check_thaw_column(const Scene& s, const std::string& run_dir, double alpha,
                                  const std::string& profile, double T_front_C,
                                  const ThawTolerances& tol) {
  const ThawConsolidation cf = thaw_column_closed_form(s, alpha);
  const ThawColumnGeometry g = thaw_column_geometry(s, T_front_C);
  ThawColumnCheck c;
  c.snapshots = compare_thaw_run(run_dir, profile, cf, g, tol);
  const std::string sp = run_dir + "/summary.json";
  std::ifstream in(sp);
  if (!in) throw std::runtime_error(sp + ": cannot open");
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& t = j.at("coupled").at("thaw_transfers");
  c.transfers = t.at("count").get<long>();
  c.transfer = t.at("overburden_N_m").get<double>();
  const auto& r = s.bodies[0].box;
  const double width = r[2] - r[0];
  const double X = c.snapshots.empty() ? NAN : cf.front(c.snapshots.back().t);
  c.transfer_ref = 0.5 * cf.gamma_buoyant * X * X * width;
  c.transfer_tol = cf.gamma_buoyant * X * s.dx * width;
  c.transfer_ok = std::abs(c.transfer - c.transfer_ref) <= c.transfer_tol;
  return c;
}

}  // namespace casmf::sph::verification
