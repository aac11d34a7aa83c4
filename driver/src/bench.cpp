#include "casmf/driver/bench.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

namespace casmf::driver {

WorkPrecision compare(const PathResult& run, int increments, const PathResult& ref,
                      int ref_points) {
  WorkPrecision w;
  if (increments <= 0 || ref_points % increments != 0)
    throw std::invalid_argument("compare: the reference's points per stage (" +
                                std::to_string(ref_points) + ") are not a multiple of " +
                                std::to_string(increments) + " increments per stage");
  const int stride = ref_points / increments;
  // on a failing reference, the failing stage is compared up to 0.95 of the stage fraction at
  // which the reference failed
  const double tcut = ref.failed ? 0.95 * ref.failure_t : 2.0;
  double qmax = 0, evmax = 0, sq = 0, sev = 0, mq = 0, mev = 0;
  long n = 0;
  std::vector<std::pair<const Row*, const Row*>> pairs;
  for (const Row& r : run.rows) {
    if (r.status == "failed") continue;
    if (r.stage == 0) {
      pairs.push_back({&r, &ref.rows[0]});
      continue;
    }
    const StageOutcome& so = run.stages[size_t(r.stage - 1)];
    const long k = r.step - so.first_step + 1;  // increment within the stage
    const StageOutcome& rs = ref.stages[size_t(r.stage - 1)];
    if (rs.end == "not_run") continue;
    const long idx = rs.first_step + k * stride - 1;
    if (ref.failed && r.stage == ref.failure_stage && double(k) / increments > tcut) continue;
    if (ref.failed && r.stage > ref.failure_stage) continue;
    if (idx > rs.last_step) continue;
    const Row* rr = nullptr;
    if (idx >= 0 && size_t(idx) < ref.rows.size() && ref.rows[size_t(idx)].step == idx)
      rr = &ref.rows[size_t(idx)];
    if (rr && rr->status != "failed") pairs.push_back({&r, rr});
  }
  for (auto [a, b] : pairs) {
    qmax = std::max(qmax, std::abs(b->q()));
    evmax = std::max(evmax, std::abs(b->ev()));
  }
  for (auto [a, b] : pairs) {
    const double eq = std::abs(a->q() - b->q()), eev = std::abs(a->ev() - b->ev());
    mq = std::max(mq, eq);
    mev = std::max(mev, eev);
    sq += eq * eq;
    sev += eev * eev;
    ++n;
  }
  qmax = std::max(qmax, 1.0);
  evmax = std::max(evmax, 1e-12);
  w.max_q = mq / qmax;
  w.max_ev = mev / evmax;
  w.rms_q = n ? std::sqrt(sq / n) / qmax : 0.0;
  w.rms_ev = n ? std::sqrt(sev / n) / evmax : 0.0;
  if (ref.failed)
    w.failure_si_error =
        run.failed ? std::abs(run.failure_si - ref.failure_si) / std::max(ref.failure_si, 1.0)
                   : 1.0;
  w.failed = run.failed && run.failure_is_error;
  w.seconds = run.seconds;
  w.sub_increments = run.sub_increments;
  return w;
}

std::vector<WorkPrecision> bench_path(const PathSpec& spec, const BenchOptions& opt,
                                      PathResult* ref_out) {
  std::vector<WorkPrecision> out;
  const PathResult ref = run_path_reference(spec, opt.reference);
  const int np = opt.reference.points_per_stage;
  WorkPrecision wr;
  wr.method = "cvode";
  wr.increments = np;
  wr.tolerance = opt.reference.rtol;
  wr.seconds = ref.seconds;
  if (ref.failed) wr.failure_si_error = 0.0;
  out.push_back(wr);
  for (int n : opt.increments) {
    RunOptions ro;
    ro.increments_override = n;
    const PathResult r = run_path(spec, ro);
    WorkPrecision w = compare(r, n, ref, np);
    w.method = "implicit";
    w.increments = n;
    out.push_back(w);
  }
  for (double tol : opt.explicit_tolerances) {
    RunOptions ro;
    ro.integrator = Integrator::explicit_reference;
    ro.explicit_tolerance = tol;
    ro.increments_override = opt.explicit_increments;
    const PathResult r = run_path(spec, ro);
    WorkPrecision w = compare(r, opt.explicit_increments, ref, np);
    w.method = "explicit";
    w.increments = opt.explicit_increments;
    w.tolerance = tol;
    out.push_back(w);
  }
  if (ref_out) *ref_out = ref;
  return out;
}

std::string work_precision_csv(const std::vector<WorkPrecision>& rows) {
  std::ostringstream o;
  o << "method,increments_per_stage,tolerance,wall_time_s,max_err_q,rms_err_q,max_err_ev,"
       "rms_err_ev,failure_si_rel_error,sub_increments\n";
  char b[512];
  for (const auto& w : rows) {
    std::snprintf(b, sizeof b, "%s,%d,%.3g,%.6g,%.6g,%.6g,%.6g,%.6g,", w.method.c_str(),
                  w.increments, w.tolerance, w.seconds, w.max_q, w.rms_q, w.max_ev, w.rms_ev);
    o << b;
    if (w.failure_si_error >= 0.0) {
      std::snprintf(b, sizeof b, "%.6g", w.failure_si_error);
      o << b;
    }
    o << "," << w.sub_increments << "\n";
  }
  return o.str();
}

}  // namespace casmf::driver
