// The sideways mode of the thermo-elastic consolidation column (issue 19; docs/sph-model.md,
// "The row-sliding mode of the solid"): a pore pressure antisymmetric across the column and
// alternating from row to row, seeded at t = 0 in a 1 m version of the shipped scene (dx 0.05,
// six particles across, heated from the top). Its rows slide sideways as the pressure pushes
// them; that sliding is invisible to the corrected velocity gradient, so nothing elastic resists
// it, and once the heave makes every pair recede only the artificial viscosity on receding pairs
// damps it. Before the viscosity acted on receding pairs the spread grew at +5.1/s from
// Tv 1 on (and the shipped scene ran away at t = 16.46 s); now it decays.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "casmf/sph/hydraulic.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "test_data.hpp"

using namespace casmf::sph;
using json = nlohmann::json;

namespace {

const double kDx = 0.05, kWidth = 0.3, kHeight = 1.0;

// rms over the rows of the slope (Pa/m) of pl - (row mean) against x - (column centre)
double sideways_spread(const Model& m) {
  const Particles<2>& P = m.P();
  std::map<long, std::vector<std::size_t>> rows;
  for (std::size_t i = 0; i < P.n_real; ++i) rows[std::lround(P.x[1][i] / kDx - 0.5)].push_back(i);
  double sum2 = 0.0;
  for (const auto& [r, ids] : rows) {
    double mean = 0.0, xc = 0.0;
    for (std::size_t i : ids) mean += m.hydro->pl[i], xc += P.x[0][i];
    mean /= double(ids.size());
    xc /= double(ids.size());
    double num = 0.0, den = 0.0;
    for (std::size_t i : ids) {
      num += (m.hydro->pl[i] - mean) * (P.x[0][i] - xc);
      den += (P.x[0][i] - xc) * (P.x[0][i] - xc);
    }
    sum2 += (num / den) * (num / den);
  }
  return std::sqrt(sum2 / double(rows.size()));
}

struct SpreadMonitor : RunMonitor {
  std::vector<std::pair<double, double>> history;  // (t, spread)
  void probes(const Model& m, double t) override { history.emplace_back(t, sideways_spread(m)); }
};

json small_column() {
  json j = test::read_data_json("scenes/thermoelastic_consolidation.json");
  j["bodies"][0]["rectangle_m"] = {0.0, 0.0, kWidth, kHeight};
  j["outputs"] = {{"profiles", json::array()},
                  {"probes", {{{"name", "mid"}, {"at_m", {0.15, 0.5}}, {"follow", "point"}}}}};
  j["time"] = {{"end_s", 1.0}, {"output_times_s", {1.0}}, {"probe_interval_s", 0.125}};
  j["coupling"].erase("reference");
  return j;
}

}  // namespace

TEST(SidewaysMode, SeededLateralPorePressureDecaysInTheHeatedColumn) {
  const json j = small_column();
  auto m = build_model(
      scene_from_json(j, test::data_path("scenes/thermoelastic_consolidation.json"), {}));
  // seed 1 Pa across the column, alternating from row to row (the shape of the run-away)
  HydraulicKernel& W = *m->hydro;
  const Particles<2>& P = m->P();
  for (std::size_t i = 0; i < P.n_real; ++i) {
    const long row = std::lround(P.x[1][i] / kDx - 0.5);
    W.pl[i] += (row % 2 ? -1.0 : 1.0) * (P.x[0][i] - 0.5 * kWidth) / kWidth;
  }
  W.apply_mirrors(W.pl);
  W.pl_prev = W.pl;
  SpreadMonitor mon;
  RunOptions o;
  o.progress = false;
  o.monitors.push_back(&mon);
  const RunResult r = run(*m, o);
  EXPECT_NEAR(r.sim_time, 1.0, 1e-12);
  ASSERT_GE(mon.history.size(), 8u);
  const auto [t0, a0] = mon.history[1];  // t = 0.25 s: consolidation over (Tv 1 at 0.19 s)
  const auto [t1, a1] = mon.history.back();
  ASSERT_TRUE(std::isfinite(a0) && std::isfinite(a1));
  ASSERT_GT(a0, 0.0);
  const double rate = std::log(std::max(a1, 1e-300) / a0) / (t1 - t0);
  // measured: 1.04e-5 Pa/m at 0.25 s to 1.8e-9 at 1 s, -11.5/s, with the viscosity on receding
  // pairs; before (approaching pairs only) 2.1e-5 to 9.6e-4 Pa/m, +5.1/s
  EXPECT_LT(rate, -3.0) << "spread " << a0 << " Pa/m at " << t0 << " s, " << a1 << " at " << t1;
  EXPECT_LT(a1, 1e-3 * a0);
}
