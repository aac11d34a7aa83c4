// The CVODE reference of a path and the implicit integrator's error against it (issue 3, section
// 5): the reference completes the paper's paths (path (b) up to its loss of controllability) and
// Table 2's drained test, does not depend on its tolerance, is approached by the explicit
// integrator, and the implicit integrator's error falls at least in proportion to the increment.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "casmf/driver/bench.hpp"
#include "casmf/driver/reference.hpp"

using namespace casmf;
using namespace casmf::driver;

namespace {

const std::string kPaths = std::string(CASMF_DATA_DIR) + "/paths/";

// One CVODE reference per path file (rtol 1e-10, 3000 points per stage), shared by the tests.
const PathResult& reference(const std::string& name) {
  static std::map<std::string, PathResult> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, run_path_reference(load_path(kPaths + name))).first;
  return it->second;
}

// substep_tolerance < 0: the path files' (the default error-controlled sub-increments); 0: one
// step per increment, the bare step law.
WorkPrecision implicit_error(const std::string& name, int n, double substep_tolerance = -1.0) {
  RunOptions ro;
  ro.increments_override = n;
  ro.substep_tolerance = substep_tolerance;
  const PathResult r = run_path(load_path(kPaths + name), ro);
  return compare(r, n, reference(name), ReferenceOptions{}.points_per_stage);
}

}  // namespace

TEST(Reference, CompletesThePaths) {
  for (const char* name : {"fig5_path_a.json", "table2_drained_m5C.json"}) {
    const PathResult& r = reference(name);
    EXPECT_FALSE(r.failed) << name << ": " << r.failure_reason;
    for (const StageOutcome& s : r.stages) EXPECT_EQ(s.end, "completed") << name << " " << s.name;
  }
  // path (b) thaws until controllability is lost, near si = 0.1 MPa (the paper's value)
  const PathResult& b = reference("fig6_path_b.json");
  ASSERT_TRUE(b.failed);
  EXPECT_EQ(b.failure_stage, 5);
  EXPECT_FALSE(b.failure_is_error);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(b.stages[size_t(k)].end, "completed");
  EXPECT_GT(b.failure_si, 0.05e6);
  EXPECT_LT(b.failure_si, 0.2e6);
  EXPECT_GT(b.failure_t, 0.9);
}

// The reference is converged in its tolerance: rtol 1e-10 and 1e-12 agree far below the errors
// that it serves to measure. (At rtol 1e-8 Table 2's freezing is off by 2e-4 in ev: with gn < 1,
// dSr/dsi is unbounded at the onset of freezing.)
TEST(Reference, IndependentOfItsTolerance) {
  for (const char* name : {"fig5_path_a.json", "table2_drained_m5C.json"}) {
    ReferenceOptions tight;
    tight.rtol = 1e-12;
    const PathResult a = run_path_reference(load_path(kPaths + name), tight);
    const WorkPrecision w =
        compare(reference(name), tight.points_per_stage, a, tight.points_per_stage);
    EXPECT_LT(w.max_q, 1e-5) << name;
    EXPECT_LT(w.max_ev, 1e-5) << name;
  }
}

// An independent check of the reference: the driver with the explicit (modified Euler) integrator
// at tight tolerance converges to it as the increments shrink.
TEST(Reference, ExplicitIntegratorConvergesToIt) {
  const std::string name = "fig5_path_a.json";
  std::vector<double> err;
  for (int n : {100, 300}) {
    RunOptions ro;
    ro.integrator = Integrator::explicit_reference;
    ro.explicit_tolerance = 1e-8;
    ro.increments_override = n;
    const PathResult r = run_path(load_path(kPaths + name), ro);
    const WorkPrecision w = compare(r, n, reference(name), ReferenceOptions{}.points_per_stage);
    err.push_back(std::max(w.max_q, w.max_ev));
  }
  EXPECT_LT(err[0], 3e-3);
  EXPECT_LT(err[1], err[0] / 3.0);
}

// Issue 3, section 5: on the paper's paths the implicit integrator's error against the CVODE
// reference falls at least in proportion to the increment size. Checked on the bare step law
// (substep_tolerance 0, one step per increment): error-controlled sub-increments bound the
// error by their tolerance rather than by the increment. Measured in the asymptotic range
// 100..3000 increments per stage: the least-squares order of the max errors in q and ev is at
// least 0.95, and each step 100 -> 300 -> 1000 -> 3000 cuts the error by at least 0.9 of the
// increment ratio (at 10 -> 30 increments the error is not yet asymptotic).
TEST(Reference, ImplicitErrorFallsWithIncrementSize) {
  const std::vector<int> ns = {100, 300, 1000, 3000};
  for (const char* name : {"fig5_path_a.json", "fig6_path_b.json"}) {
    std::vector<WorkPrecision> w;
    for (int n : ns) w.push_back(implicit_error(name, n, 0.0));
    auto check = [&](const char* what, auto get) {
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (size_t i = 0; i < ns.size(); ++i) {
        const double x = std::log(double(ns[i])), y = std::log(get(w[i]));
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
      }
      const double m = double(ns.size());
      const double order = -(m * sxy - sx * sy) / (m * sxx - sx * sx);
      EXPECT_GE(order, 0.95) << name << " " << what;
      for (size_t i = 1; i < ns.size(); ++i)
        EXPECT_GE(get(w[i - 1]) / get(w[i]), 0.9 * double(ns[i]) / double(ns[i - 1]))
            << name << " " << what << " " << ns[i - 1] << " -> " << ns[i];
    };
    check("max ev", [](const WorkPrecision& x) { return x.max_ev; });
    check("rms ev", [](const WorkPrecision& x) { return x.rms_ev; });
    // q is a stress control of path (b) (its error is round-off): its order is checked on (a)
    if (std::string(name) == "fig5_path_a.json") {
      check("max q", [](const WorkPrecision& x) { return x.max_q; });
    }
    if (reference(name).failed) {
      EXPECT_LT(w.back().failure_si_error, w.front().failure_si_error / 10.0) << name;
    }
  }
}

// Issue 3, section 5: below 1e-4 relative at 3000 increments per stage, with the default
// error-controlled sub-increments (the bare step law gives 7.3e-4 on path (a), 6.8e-4 on (b)).
// Also the target of section 4: within 1e-3 at 100 increments per stage.
TEST(Reference, ImplicitErrorBelow1e4At3000) {
  for (const char* name : {"fig5_path_a.json", "fig6_path_b.json"}) {
    const WorkPrecision w = implicit_error(name, 3000);
    EXPECT_LT(w.max_q, 1e-4) << name;
    EXPECT_LT(w.max_ev, 1e-4) << name;
  }
}

TEST(Reference, ImplicitErrorBelow1e3At100) {
  for (const char* name : {"fig5_path_a.json", "fig6_path_b.json", "table2_drained_m5C.json"}) {
    const WorkPrecision w = implicit_error(name, 100);
    EXPECT_LT(w.max_q, 1e-3) << name;
    EXPECT_LT(w.max_ev, 1e-3) << name;
    EXPECT_GT(w.sub_increments, 5 * 100) << name;  // the sub-increments did the work
  }
}
