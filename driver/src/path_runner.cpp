// Stages -> increments -> sub-increments: the stage and increment loops, the error-controlled
// sub-increments (step doubling with Richardson extrapolation), the loss of controllability and
// stop_when (docs/path-files.md). One (sub-)increment is in mixed_control.cpp.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "runner.hpp"

namespace casmf::driver {
namespace detail {

namespace {
using Clock = std::chrono::steady_clock;

// Richardson extrapolation of step doubling: the step's error is first order, so two half steps
// carry half the error of one step and 2 two - one cancels its leading term. Applied to the
// stress, strains, void ratio and hardening variables; s0 (a maximum of the suction) is exact,
// R is kept in (0, 1]. Falls back on the two half steps where extrapolation leaves the state's
// admissible range.
Point extrapolated(const StagePlan& pl, const Point& two, const Point& one) {
  if (!kExtrapolate) return two;
  Point x = two;
  auto ex = [](double a, double b) { return 2.0 * a - b; };
  x.s.sig = 2.0 * two.s.sig - one.s.sig;
  x.eps = 2.0 * two.eps - one.eps;
  x.s.p0 = ex(two.s.p0, one.s.p0);
  x.s.e = ex(two.s.e, one.s.e);
  x.s.R = std::min(1.0, ex(two.s.R, one.s.R));
  x.s.ev_p = ex(two.s.ev_p, one.s.ev_p);
  x.s.eq_p = std::max(0.0, ex(two.s.eq_p, one.s.eq_p));
  x.s.ev_sp = ex(two.s.ev_sp, one.s.ev_sp);
  // the controlled components, met by both, are kept from the two half steps
  for (int i = 0; i < 6; ++i) {
    if (pl.mode[i] == Mode::stress)
      x.s.sig[i] = two.s.sig[i];
    else
      x.eps[i] = two.eps[i];
  }
  if (!(x.s.p0 > 0.0 && x.s.e > 0.0 && x.s.R > 0.0 && x.s.sig.allFinite())) return two;
  return x;
}

}  // namespace

// Local error estimate of step doubling: the difference between one step and two half steps
// over the same sub-increment, in the quantities the controls leave free (strain of the
// stress-controlled components, stress relative to the largest stress component of the strain-
// controlled ones) and in the void ratio (relative to the specific volume).
double Runner::local_error(const StagePlan& pl, const Point& one, const Point& two) const {
  const double sscale = std::max({one.s.sig.cwiseAbs().maxCoeff(), two.s.sig.cwiseAbs().maxCoeff(),
                                  spec_.material.params.p_min});
  double err = std::abs(one.s.e - two.s.e) / (1.0 + two.s.e);
  for (int i = 0; i < 6; ++i) {
    if (pl.mode[i] == Mode::stress)
      err = std::max(err, std::abs(one.eps[i] - two.eps[i]));
    else
      err = std::max(err, std::abs(one.s.sig[i] - two.s.sig[i]) / sscale);
  }
  return err;
}

void Runner::push_row(PathResult& res, int stage, const std::string& status, int iters) {
  Row w;
  w.stage = stage;
  w.step = step_;
  w.T = cur_.T;
  w.si = model_.suction(cur_.T);
  w.Sr = model_.saturation(w.si);
  w.state = cur_.s;
  w.eps = cur_.eps;
  const Vec6 d = cur_.eps - eps_stage0_;
  w.ea_stage = -d[2];
  w.ev_stage = volumetric_strain(d);
  w.pc = model_.pc(cur_.s.p0, w.si);
  if (undrained_ && w.si <= 0.0) {
    w.has_u = true;
    w.u_exc = (w.q() - q_stage0_) / 3.0 - (w.p_star() - pstar_stage0_);
  }
  w.iters = iters;
  w.status = status;
  res.rows.push_back(w);
}

PathResult Runner::run() {
  const auto t0 = Clock::now();
  PathResult res;
  cur_.T = spec_.T0;
  const double si0 = model_.suction(cur_.T);
  cur_.s = model_.initial_state(spec_.sig_star0, spec_.p0, std::max(spec_.s0, si0), spec_.e0, si0);
  push_row(res, 0, "elastic", 0);
  res.stages = not_run_outcomes(spec_);
  for (size_t k = 0; k < spec_.stages.size() && !res.failed; ++k) run_stage(res, k);
  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

// The stage's plan and bookkeeping, the tangent of a zero step for the first predictor, and the
// error control of its sub-increments.
StageControl Runner::begin_stage(const Stage& st) {
  StageControl c;
  c.st = &st;
  const double si_now = model_.suction(cur_.T);
  const double Sr_now = model_.saturation(si_now);
  c.pl = plan_stage(st, net_from_star(cur_.s.sig, Sr_now, si_now), cur_.eps, cur_.T);
  eps_stage0_ = cur_.eps;
  q_stage0_ = deviatoric_q(cur_.s.sig);
  pstar_stage0_ = mean_pressure(cur_.s.sig);
  undrained_ = c.pl.undrained;
  {  // tangent for the first predictor: a zero step
    StepInput z;
    z.T_n = z.T_np1 = cur_.T;
    const StepResult r0 = model_.integrate(cur_.s, z);
    cur_.K = r0.tangent;
    cur_.dsdT = r0.dsig_dT;
  }
  c.n = opt_.increments_override > 0 ? opt_.increments_override : st.increments;
  c.tol = opt_.substep_tolerance >= 0.0 ? opt_.substep_tolerance : st.substep_tolerance;
  // the explicit reference controls its own error inside each step
  c.adaptive = c.tol > 0.0 && opt_.integrator == Integrator::implicit;
  c.h_max = 1.0 / c.n;
  c.h = c.h_max;
  c.t = 0.0;
  return c;
}

void Runner::run_stage(PathResult& res, std::size_t k) {
  const Stage& st = spec_.stages[k];
  const int si_idx = int(k) + 1;
  StageOutcome& so = res.stages[k];
  so.first_step = step_ + 1;
  so.end = "completed";
  StageControl c = begin_stage(st);
  for (int inc = 0; inc < c.n; ++inc) {
    Increment x = begin_increment(c, inc);
    run_increment(res, c, x);
    res.newton_iterations += x.iters;
    res.sub_increments += x.accepted;
    x.sub = x.sub || x.accepted > 1;
    ++step_;
    if (c.t < x.t_b) {  // the controls cannot be met: loss of controllability
      record_failure(res, so, st, si_idx, inc, c, x);
      break;
    }
    push_row(res, si_idx, x.status(), x.iters);
    if (stop_when_met(st, res.rows.back())) {
      so.end = "stop_when";
      break;
    }
  }
  so.last_step = step_;
}

Increment Runner::begin_increment(const StageControl& c, int inc) const {
  Increment x;
  x.t_b = double(inc + 1) / c.n;
  x.adapt = c.adaptive;
  x.dt = x.adapt ? std::min(c.h, x.t_b - c.t) : x.t_b - c.t;
  x.dt_min = (x.t_b - c.t) * std::ldexp(1.0, -opt_.max_halvings);
  // Error control does not refine below 1e-6 of the stage: near a loss of controllability
  // the strain rate, and with it the error estimate, grow without bound.
  x.dt_err_min = std::max(x.dt_min, std::min(kMinSubstep, x.t_b - c.t));
  x.start = cur_;
  x.t_start = c.t;
  x.start_extrapolated = extrapolated_;
  return x;
}

// attempt() from `from` to t, counted in the run's attempts and the increment's iterations.
bool Runner::counted_attempt(PathResult& res, const StageControl& c, Increment& x,
                             const Point& from, double t, Attempt& a) const {
  a = attempt(c.pl, *c.st, from, t);
  ++res.step_attempts;
  x.iters += a.iters;
  return a.ok;
}

// The sub-increments of one increment, up to its end t_b or until they cannot meet the controls.
void Runner::run_increment(PathResult& res, StageControl& c, Increment& x) {
  while (c.t < x.t_b) {
    // equal sub-increments over what is left of the increment, none longer than dt
    const double left = x.t_b - c.t;
    const double m = std::ceil(left / x.dt * (1.0 - 1e-12));
    const bool last = m <= 1.0;
    const double tt = last ? x.t_b : c.t + left / m;
    const double used = tt - c.t;
    Attempt a;
    bool ok = counted_attempt(res, c, x, cur_, tt, a);
    Point next;
    double err = 0.0;
    if (ok) {
      next = advance(c.pl, a, tt);
      next.eps += cur_.eps;
    }
    if (ok && x.adapt) {  // step doubling: the same sub-increment as two half steps
      const Halves hv = check_by_halves(res, c, x, tt, used, a, next, err);
      if (hv == Halves::rejected) continue;
      ok = hv == Halves::accepted;
    }
    if (!ok && extrapolated_) {  // restart from the two half steps, not extrapolated
      cur_ = plain_;
      extrapolated_ = false;
      continue;
    }
    if (ok)
      accept(c, x, next, a, tt, used, last, err);
    else if (!retreat(c, x, a, used))
      break;
  }
}

// The sub-increment from c.t to tt again as two half steps: `err` is the local error per unit of
// stage; a sub-increment with too large an error is rejected (x.dt shortened); an accepted one
// leaves the extrapolated state in `next`.
Runner::Halves Runner::check_by_halves(PathResult& res, StageControl& c, Increment& x, double tt,
                                       double used, Attempt& a, Point& next, double& err) {
  const double tm = c.t + 0.5 * used;
  Attempt b1, b2;
  if (!counted_attempt(res, c, x, cur_, tm, b1)) {
    a.why = b1.why;
    return Halves::failed;
  }
  Point mid = advance(c.pl, b1, tm);
  mid.eps += cur_.eps;
  if (!counted_attempt(res, c, x, mid, tt, b2)) {
    a.why = b2.why;
    return Halves::failed;
  }
  Point two = advance(c.pl, b2, tt);
  two.eps += mid.eps;
  // error per unit of stage: the errors of a stage's sub-increments add up to about tol whatever
  // their number
  err = local_error(c.pl, next, two) / (c.tol * used);
  if (!std::isfinite(err)) err = 1e300;
  if (err > 1.0 && used > x.dt_err_min) {  // reject: a shorter sub-increment
    x.dt = std::max(used * std::max(0.2, 0.9 / err), x.dt_err_min);
    c.h = std::min(c.h, x.dt);
    x.sub = true;
    return Halves::rejected;
  }
  x.note(b1.r.status);
  x.note(b2.r.status);
  plain_ = two;
  next = extrapolated(c.pl, two, next);
  extrapolated_ = kExtrapolate;
  a.r.status = b2.r.status;
  return Halves::accepted;
}

// An accepted sub-increment; under error control, the next preferred sub-increment.
void Runner::accept(StageControl& c, Increment& x, const Point& next, const Attempt& a, double tt,
                    double used, bool last, double err) {
  if (!x.adapt) extrapolated_ = false;
  cur_ = next;
  c.t = tt;
  ++x.accepted;
  x.note(a.r.status);
  if (!x.adapt) return;
  // first-order step: the local error grows with the square of the sub-increment, the error per
  // unit of stage in proportion to it
  const double grow = std::clamp(0.9 / std::max(err, 0.45), 0.2, 2.0);
  const double hn = std::min(c.h_max, used * grow);
  if (last && used < c.h)  // clipped to the increment's end: used says little of h
    c.h = std::min(c.h_max, grow < 1.0 ? std::min(c.h, hn) : std::max(c.h, hn));
  else
    c.h = hn;
  c.h = std::max(c.h, x.dt_err_min);
  x.dt = c.h;
}

// A failed sub-increment: halve it; false when it falls below dt_min with the bare step law.
bool Runner::retreat(StageControl& c, Increment& x, const Attempt& a, double used) {
  x.why = a.why;
  x.dt = 0.5 * used;
  if (x.adapt) c.h = std::min(c.h, x.dt);
  x.sub = true;
  if (!(x.dt < x.dt_min)) return true;
  if (!x.adapt) return false;
  // the sub-increments could not meet the controls: the increment again, from its start, with
  // the bare step law (never worse than sub-stepping off)
  x.adapt = false;
  cur_ = x.start;
  c.t = x.t_start;
  extrapolated_ = x.start_extrapolated;
  x.accepted = 0;
  x.dt = x.t_b - c.t;
  return true;
}

void Runner::record_failure(PathResult& res, StageOutcome& so, const Stage& st, int stage, int inc,
                            const StageControl& c, const Increment& x) {
  push_row(res, stage, "failed", x.iters);
  res.failed = true;
  res.failure_is_error = !st.stop_on_failure;
  res.failure_stage = stage;
  res.failure_T = cur_.T;
  res.failure_t = c.t;
  res.failure_si = model_.suction(cur_.T);
  res.failure_ea = -cur_.eps[2];
  res.failure_eq = deviatoric_strain(cur_.eps);
  char buf[256];
  std::snprintf(buf, sizeof buf, "stage %d (%s), increment %d of %d, at %.4g of the stage: %s",
                stage, so.type.c_str(), inc + 1, c.n, c.t, x.why.c_str());
  res.failure_reason = buf;
  so.end = "failed";
  so.message = buf;
}

bool Runner::stop_when_met(const Stage& st, const Row& w) const {
  bool stop = false;
  for (const auto& [key, bound] : st.stop_when) {
    const Vec6 d = cur_.eps - eps_stage0_;
    if (key == "eq_stage") stop |= deviatoric_strain(d) >= bound;
    if (key == "ea_stage") stop |= std::abs(w.ea_stage) >= bound;
    if (key == "ev_stage") stop |= std::abs(w.ev_stage) >= bound;
    if (key == "q") stop |= w.q() >= bound;
    if (key == "si_below") stop |= w.si <= bound;
    if (key == "si_above") stop |= w.si >= bound;
  }
  return stop;
}

}  // namespace detail

PathResult run_path(const PathSpec& spec, const RunOptions& opt) {
  detail::Runner r(spec, opt);
  return r.run();
}

}  // namespace casmf::driver
