// The path runner (private to the driver): stages -> increments -> sub-increments. One
// (sub-)increment under mixed stress/strain control is in mixed_control.cpp (predictor, Newton on
// the stress-controlled components with the consistent tangent, controllability); the stage and
// increment loops with the error-controlled sub-increments are in path_runner.cpp
// (docs/path-files.md).
#pragma once
#include <string>

#include "casmf/driver/path.hpp"

namespace casmf::driver::detail {

constexpr bool kExtrapolate = true;
constexpr double kMinSubstep = 1e-6;  // stage fraction

// Round-off shear or deviatoric strain increments set to zero (see mixed_control.cpp).
void snap(Vec6& d);

struct Attempt {
  bool ok = false;
  StepResult r;
  Vec6 deps = Vec6::Zero();
  int iters = 0;
  std::string why;
};

// A point of the integration: the state and what the next step's predictor needs.
struct Point {
  MaterialState s;
  Vec6 eps = Vec6::Zero();
  double T = 0.0;
  Mat6 K = Mat6::Zero();  // last tangent, for the predictor
  Vec6 dsdT = Vec6::Zero();
};

// What a stage's increments share: the plan, the error control and the preferred
// sub-increment h, which is carried from one increment to the next.
struct StageControl {
  const Stage* st = nullptr;
  StagePlan pl;
  int n = 0;         // increments
  double tol = 0.0;  // substep tolerance
  bool adaptive = false;
  double h_max = 0.0;  // sub-increments never exceed the user's increment
  double h = 0.0;      // preferred sub-increment (stage fraction)
  double t = 0.0;      // stage fraction reached
};

// One increment's sub-stepping: its end, step sizes and what its sub-increments met.
struct Increment {
  double t_b = 0.0;         // the increment's end (stage fraction)
  bool adapt = false;       // off for a retry of the increment with the bare step law
  double dt = 0.0;          // the next sub-increment, at most
  double dt_min = 0.0;      // below it the increment fails
  double dt_err_min = 0.0;  // error control does not refine below it
  bool sub = false, apex = false, plastic = false;
  int iters = 0, accepted = 0;
  std::string why;
  Point start;  // for the retry with the bare step law
  double t_start = 0.0;
  bool start_extrapolated = false;
  void note(Status s) {
    apex = apex || s == Status::apex;
    plastic = plastic || s == Status::plastic;
    sub = sub || s == Status::substepped;
  }
  const char* status() const {
    return apex ? "apex" : (sub ? "substepped" : (plastic ? "plastic" : "elastic"));
  }
};

class Runner {
 public:
  Runner(const PathSpec& s, const RunOptions& o) : spec_(s), opt_(o), model_(s.material.params) {}
  PathResult run();

 private:
  // mixed_control.cpp
  StepResult step(const MaterialState& n, const StepInput& in) const;
  Vec6 predictor(const StagePlan& pl, const Point& from, double t_b) const;
  Attempt solve(const StagePlan& pl, double tol, const Point& from, double t_b,
                const Vec6& guess) const;
  Attempt attempt(const StagePlan& pl, const Stage& st, const Point& from, double t_b) const;
  Point advance(const StagePlan& pl, const Attempt& a, double t_b) const;
  double control_det_ratio(const StagePlan& pl, const StepResult& r) const;
  // path_runner.cpp
  void run_stage(PathResult& res, std::size_t k);
  StageControl begin_stage(const Stage& st);
  Increment begin_increment(const StageControl& c, int inc) const;
  void run_increment(PathResult& res, StageControl& c, Increment& x);
  bool counted_attempt(PathResult& res, const StageControl& c, Increment& x, const Point& from,
                       double t, Attempt& a) const;
  enum class Halves { accepted, rejected, failed };
  Halves check_by_halves(PathResult& res, StageControl& c, Increment& x, double tt, double used,
                         Attempt& a, Point& next, double& err);
  void accept(StageControl& c, Increment& x, const Point& next, const Attempt& a, double tt,
              double used, bool last, double err);
  bool retreat(StageControl& c, Increment& x, const Attempt& a, double used);
  void record_failure(PathResult& res, StageOutcome& so, const Stage& st, int stage, int inc,
                      const StageControl& c, const Increment& x);
  bool stop_when_met(const Stage& st, const Row& w) const;
  double local_error(const StagePlan& pl, const Point& one, const Point& two) const;
  void push_row(PathResult& res, int stage, const std::string& status, int iters);

  const PathSpec& spec_;
  RunOptions opt_;
  CasmfModel model_;
  Point cur_;    // current state
  Point plain_;  // the two half steps behind an extrapolated cur_ (fallback)
  bool extrapolated_ = false;
  long step_ = 0;
  // stage bookkeeping
  Vec6 eps_stage0_ = Vec6::Zero();
  double q_stage0_ = 0.0, pstar_stage0_ = 0.0;
  bool undrained_ = false;
};

}  // namespace casmf::driver::detail
