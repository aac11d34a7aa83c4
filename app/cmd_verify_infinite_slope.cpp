// `casmf verify` case sph_infinite_slope: the infinite thawing-slope strips (McRoberts and
// Morgenstern; docs/thaw-mechanism.md section 15) run coupled (heat, pore water, mechanics,
// quasi-static with the fixed-stress split), each against its closed-form FS: FS 1.15 passes when
// every macro step through the thaw of the 3 m layer (36.5 s) settles; FS 0.85 when one does not
// by the time the thawed layer is one kernel support deep plus two macro steps. Full: the four
// strips (drained R = 0.05 and R = 1; about a minute or two each on one thread); --quick: the
// fast drained pair (1.5 m layer to 3 s; seconds).
#include <cmath>
#include <filesystem>

#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/infinite_slope_check.hpp"
#include "cli.hpp"
#include "verify_scene.hpp"

namespace casmf::cli {
namespace {

std::string outcome_note(const sph::verification::InfiniteSlopeCheck& c) {
  const auto& o = c.run;
  std::string s = "FS " + std::to_string(c.cf.fs()) + ", R " + std::to_string(c.cf.R()) +
                  ", tan beta " + std::to_string(c.cf.tan_beta) + ": " +
                  std::to_string(o.unsettled) + " unsettled macro steps";
  if (o.lost()) s += ", the first ending at " + std::to_string(o.first_unsettled_s) + " s";
  if (!c.expect_stable) s += " (deadline " + std::to_string(c.deadline) + " s)";
  return s + " of " + std::to_string(o.end_s) + " s";
}

std::vector<CaseRow> sph_infinite_slope(const std::string& out_dir, bool quick) {
  namespace ver = sph::verification;
  const double alpha = 0.4965;  // the scenes' Neumann thaw coefficient (m/s^0.5)
  std::vector<CaseRow> rows;
  const std::vector<const char*> names =
      quick ? std::vector<const char*>{"infinite_slope_drained_stable_quick",
                                       "infinite_slope_drained_unstable_quick"}
            : std::vector<const char*>{"infinite_slope_drained_stable",
                                       "infinite_slope_drained_unstable",
                                       "infinite_slope_r1_stable", "infinite_slope_r1_unstable"};
  for (const char* name : names) {
    VerifySceneRun run;
    if (!run_verify_scene(name, out_dir, rows, run)) continue;
    const sph::Model* m = run.model.get();
    const sph::RunResult& r = run.result;
    const ver::InfiniteSlopeCheck c = ver::check_infinite_slope(m->scene, run.out_dir, alpha);
    // stable: the error is the count of unsettled steps (tolerance: none, 0.5 for the check);
    // unstable: the first unsettled time over the deadline (passes at <= 1)
    if (c.expect_stable)
      rows.push_back(check_row(std::string("sph: ") + name + " unsettled macro steps",
                               double(c.run.unsettled), 0.5, r.wall_s, c.ok, outcome_note(c)));
    else
      rows.push_back(check_row(std::string("sph: ") + name + " first unsettled / deadline",
                               c.run.lost() ? c.run.first_unsettled_s / c.deadline : INFINITY,
                               1.0 + 1e-12, r.wall_s, c.ok, outcome_note(c)));
  }
  return rows;
}

const VerifyRegistrar infinite_slope_ver({"sph_infinite_slope", 55, sph_infinite_slope});

}  // namespace
}  // namespace casmf::cli
