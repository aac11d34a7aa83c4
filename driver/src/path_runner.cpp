// Stages -> increments; mixed stress/strain control by Newton on the stress-controlled
// components with the consistent tangent; sub-increments; loss of controllability; stop_when.
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "casmf/driver/path.hpp"
#include "casmf/explicit_reference.hpp"

namespace casmf::driver {

const char* stage_type_name(StageType t) {
  switch (t) {
    case StageType::temperature:
      return "temperature";
    case StageType::isotropic:
      return "isotropic";
    case StageType::pq:
      return "pq";
    case StageType::triaxial_drained:
      return "triaxial_drained";
    case StageType::triaxial_undrained:
      return "triaxial_undrained";
    case StageType::oedometric:
      return "oedometric";
    case StageType::simple_shear:
      return "simple_shear";
    case StageType::mixed:
      return "mixed";
  }
  return "?";
}

double Row::p_net() const {
  return mean_pressure(net_from_star(state.sig, Sr, si));
}

int StagePlan::n_stress() const {
  int n = 0;
  for (Mode m : mode) n += m == Mode::stress;
  return n;
}

StagePlan plan_stage(const Stage& st, const Vec6& sig_net, const Vec6& eps, double T) {
  StagePlan pl;
  pl.T_start = T;
  pl.T_end = st.has_T ? st.T_end : T;
  pl.mode.fill(Mode::stress);
  Vec6 end_net = sig_net;  // stress targets at the end of the stage
  Vec6 de = Vec6::Zero();  // strain increments of strain-controlled components
  auto strain_all = [&]() { pl.mode.fill(Mode::strain); };
  switch (st.type) {
    case StageType::temperature:
      break;
    case StageType::isotropic:
      end_net << -st.p, -st.p, -st.p, 0, 0, 0;
      break;
    case StageType::pq:
      end_net << -(st.p - st.q / 3.0), -(st.p - st.q / 3.0), -(st.p + 2.0 * st.q / 3.0), 0, 0, 0;
      break;
    case StageType::triaxial_drained:
      if (st.has_q) {
        end_net[2] = sig_net[0] - st.q;  // q = sigma_r - sigma_a (tension +)
      } else {
        pl.mode[2] = Mode::strain;
        de[2] = -st.axial_strain;
      }
      break;
    case StageType::triaxial_undrained:
      strain_all();
      de[2] = -st.axial_strain;
      de[0] = de[1] = 0.5 * st.axial_strain;
      pl.undrained = true;
      break;
    case StageType::oedometric:
      strain_all();
      if (st.has_axial_stress) {
        pl.mode[2] = Mode::stress;
        end_net[2] = -st.axial_stress;
      } else {
        de[2] = -st.axial_strain;
      }
      break;
    case StageType::simple_shear:
      strain_all();
      de[5] = 0.5 * st.shear_strain;  // eps_zx = gamma_zx / 2
      break;
    case StageType::mixed:
      for (int i = 0; i < 6; ++i) {
        pl.mode[i] = st.control[i].mode;
        if (pl.mode[i] == Mode::stress)
          end_net[i] = st.control[i].value;
        else
          de[i] = st.control[i].value;
      }
      break;
  }
  for (int i = 0; i < 6; ++i) {
    if (pl.mode[i] == Mode::stress) {
      pl.start[i] = sig_net[i];
      pl.delta[i] = end_net[i] - sig_net[i];
    } else {
      pl.start[i] = eps[i];
      pl.delta[i] = de[i];
    }
  }
  return pl;
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr bool kExtrapolate = true;
constexpr double kMinSubstep = 1e-6;  // stage fraction

// Round-off shear or deviatoric strain increments (1e-13 of the increment) are set to zero:
// libcasmf's return mapping fails for a nearly isotropic trial state at the vertex of the
// Rowe potential with some parameter sets (Table 2), and isotropic paths should stay isotropic.
void snap(Vec6& d) {
  const double big = d.cwiseAbs().maxCoeff();
  if (!(big > 0.0)) return;
  for (int i = 3; i < 6; ++i)
    if (std::abs(d[i]) < 1e-13 * big) d[i] = 0.0;
  const double m = trace(d) / 3.0;
  bool iso = true;
  for (int i = 0; i < 3; ++i) iso = iso && std::abs(d[i] - m) < 1e-13 * big;
  if (iso) d[0] = d[1] = d[2] = m;
}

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

class Runner {
 public:
  Runner(const PathSpec& s, const RunOptions& o) : spec_(s), opt_(o), model_(s.material.params) {}
  PathResult run();

 private:
  StepResult step(const MaterialState& n, const StepInput& in) const;
  Attempt solve(const StagePlan& pl, double tol, const Point& from, double t_b,
                const Vec6& guess) const;
  Attempt attempt(const StagePlan& pl, const Stage& st, const Point& from, double t_b) const;
  Point advance(const StagePlan& pl, const Attempt& a, double t_b) const;
  double local_error(const StagePlan& pl, const Point& one, const Point& two) const;
  double control_det_ratio(const StagePlan& pl, const StepResult& r) const;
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

StepResult Runner::step(const MaterialState& n, const StepInput& in) const {
  StepResult r = model_.integrate(n, in);
  if (opt_.integrator == Integrator::explicit_reference && r.status != Status::failed) {
    ExplicitOptions eo;
    eo.tolerance = opt_.explicit_tolerance;
    const ExplicitResult x = integrate_explicit(spec_.material.params, n, in, eo);
    if (!x.ok) {
      r.status = Status::failed;
      return r;
    }
    r.state = x.state;  // the tangent of the implicit step serves as Newton's Jacobian
  }
  return r;
}

// Newton on the stress-controlled components for the step from `from` to t_b.
Attempt Runner::solve(const StagePlan& pl, double tol, const Point& from, double t_b,
                      const Vec6& guess) const {
  Attempt a;
  StepInput in;
  in.T_n = from.T;
  in.T_np1 = pl.T_start + t_b * (pl.T_end - pl.T_start);
  const double si = model_.suction(in.T_np1);
  const double Sr = model_.saturation(si);
  std::vector<int> S, E;
  for (int i = 0; i < 6; ++i) (pl.mode[i] == Mode::stress ? S : E).push_back(i);
  const Vec6 target = pl.start + t_b * pl.delta;
  Vec6 target_star = target;
  for (int i : S)
    if (i < 3) target_star[i] -= Sr * si;
  Vec6 deps = guess;
  for (int i : E) deps[i] = target[i] - from.eps[i];
  snap(deps);
  const int ns = int(S.size());
  double scale = spec_.material.params.p_min;
  for (int i : S) scale = std::max(scale, std::abs(target[i]));
  const int max_it = 30;
  for (int it = 0; it <= max_it; ++it) {
    in.deps = deps;
    a.r = step(from.s, in);
    a.iters += a.r.iterations;
    if (a.r.status == Status::failed) {
      a.why = "the integrator failed";

      return a;
    }
    if (ns == 0) break;
    Eigen::VectorXd res(ns);
    for (int k = 0; k < ns; ++k) res[k] = a.r.state.sig[S[k]] - target_star[S[k]];
    if (res.cwiseAbs().maxCoeff() <= tol * scale) {
      a.ok = true;
      a.deps = deps;
      return a;
    }
    if (it == max_it) break;
    Eigen::MatrixXd Kss(ns, ns);
    for (int k = 0; k < ns; ++k)
      for (int l = 0; l < ns; ++l) Kss(k, l) = a.r.tangent(S[k], S[l]);
    // Minimum-norm solve: at the vertex of the Rowe potential (isotropic plastic states) the
    // tangent has no deviatoric block, the deviatoric strain is not determined by the
    // controls, and the symmetric (minimum-norm) correction is the one wanted.
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> lu(Kss);
    Eigen::VectorXd dx = lu.solve(res);
    // A Newton correction larger than a few per cent strain is a runaway: cut it.
    const double big = dx.cwiseAbs().maxCoeff();
    if (!std::isfinite(big)) {
      a.why = "Newton diverged";
      return a;
    }
    if (big > 0.02) dx *= 0.02 / big;
    for (int k = 0; k < ns; ++k) deps[S[k]] -= dx[k];
    snap(deps);
  }
  if (ns == 0) {
    a.ok = true;
    a.deps = deps;
    return a;
  }
  a.why = "Newton on the stress controls did not converge";
  return a;
}

// One (sub-)increment from `from` to the stage fraction t_b: predictor from the last tangent,
// Newton on the stress controls, and the controllability check.
Attempt Runner::attempt(const StagePlan& pl, const Stage& st, const Point& from, double t_b) const {
  Vec6 guess = Vec6::Zero();
  {
    std::vector<int> S, E;
    for (int i = 0; i < 6; ++i) (pl.mode[i] == Mode::stress ? S : E).push_back(i);
    const double Tb = pl.T_start + t_b * (pl.T_end - pl.T_start);
    const double sib = model_.suction(Tb), Srb = model_.saturation(sib);
    const Vec6 target = pl.start + t_b * pl.delta;
    for (int i : E) guess[i] = target[i] - from.eps[i];
    if (!S.empty()) {
      const int ns = int(S.size());
      Eigen::MatrixXd A(ns, ns);
      Eigen::VectorXd b(ns);
      for (int a = 0; a < ns; ++a) {
        const int i = S[a];
        b[a] = target[i] - (i < 3 ? Srb * sib : 0.0) - from.s.sig[i] - from.dsdT[i] * (Tb - from.T);
        for (int j : E) b[a] -= from.K(i, j) * guess[j];
        for (int c = 0; c < ns; ++c) A(a, c) = from.K(i, S[c]);
      }
      const Eigen::VectorXd x = A.completeOrthogonalDecomposition().solve(b);
      if (x.allFinite())
        for (int a = 0; a < ns; ++a) guess[S[a]] = x[a];
    }
  }
  Attempt a = solve(pl, st.tolerance, from, t_b, guess);
  if (a.ok && pl.n_stress() > 0) {
    const double ratio = control_det_ratio(pl, a.r);
    if (!(ratio > -opt_.singular_tolerance)) {
      a.ok = false;
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "tangent on the stress-controlled components is singular "
                    "(det ratio to elastic %.3g)",
                    ratio);
      a.why = buf;
    }
  }
  return a;
}

Point Runner::advance(const StagePlan& pl, const Attempt& a, double t_b) const {
  Point p;
  p.s = a.r.state;
  // an isotropic state to round-off is made exactly isotropic (see snap())
  if (deviatoric_q(p.s.sig) < 1e-12 * std::abs(mean_pressure(p.s.sig)))
    p.s.sig = -mean_pressure(p.s.sig) * identity6();
  p.eps = a.deps;  // the caller adds the start strain
  p.T = pl.T_start + t_b * (pl.T_end - pl.T_start);
  p.K = a.r.tangent;
  p.dsdT = a.r.dsig_dT;
  return p;
}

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

// det of the algorithmic tangent restricted to the stress-controlled components, relative to
// that of the elastic tangent at the same state (1 elastic, <= 0 beyond a limit point).
double Runner::control_det_ratio(const StagePlan& pl, const StepResult& r) const {
  std::vector<int> S;
  for (int i = 0; i < 6; ++i)
    if (pl.mode[i] == Mode::stress) S.push_back(i);
  if (S.empty()) return 1.0;
  StepInput z;
  z.T_n = z.T_np1 = pl.T_end;  // only the suction's level matters for the elastic tangent
  z.prescribed_suction = true;
  z.si_n = z.si_np1 = r.si;
  MaterialState st = r.state;
  st.R = 1.0;  // make the zero step elastic whatever the state's R
  const StepResult el = model_.integrate(st, z);
  const int ns = int(S.size());
  Eigen::MatrixXd A(ns, ns), B(ns, ns);
  for (int k = 0; k < ns; ++k)
    for (int l = 0; l < ns; ++l) {
      A(k, l) = r.tangent(S[k], S[l]);
      B(k, l) = el.tangent(S[k], S[l]);
    }
  const double db = B.determinant();
  if (!(std::abs(db) > 0.0)) return 1.0;
  return A.determinant() / db;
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
  for (size_t k = 0; k < spec_.stages.size() && !res.failed; ++k) {
    const Stage& st = spec_.stages[k];
    const int si_idx = int(k) + 1;
    StageOutcome& so = res.stages[k];
    so.first_step = step_ + 1;
    so.end = "completed";
    const double si_now = model_.suction(cur_.T);
    const double Sr_now = model_.saturation(si_now);
    const StagePlan pl =
        plan_stage(st, net_from_star(cur_.s.sig, Sr_now, si_now), cur_.eps, cur_.T);
    eps_stage0_ = cur_.eps;
    q_stage0_ = deviatoric_q(cur_.s.sig);
    pstar_stage0_ = mean_pressure(cur_.s.sig);
    undrained_ = pl.undrained;
    {  // tangent for the first predictor: a zero step
      StepInput z;
      z.T_n = z.T_np1 = cur_.T;
      const StepResult r0 = model_.integrate(cur_.s, z);
      cur_.K = r0.tangent;
      cur_.dsdT = r0.dsig_dT;
    }
    const int n = opt_.increments_override > 0 ? opt_.increments_override : st.increments;
    const double tol =
        opt_.substep_tolerance >= 0.0 ? opt_.substep_tolerance : st.substep_tolerance;
    // the explicit reference controls its own error inside each step
    const bool adaptive = tol > 0.0 && opt_.integrator == Integrator::implicit;
    const double h_max = 1.0 / n;  // sub-increments never exceed the user's increment
    double h = h_max;              // preferred sub-increment (stage fraction), carried on
    double t = 0.0;
    for (int inc = 0; inc < n; ++inc) {
      const double t_b = double(inc + 1) / n;
      bool adapt = adaptive;  // off for a retry of the increment with the bare step law
      double dt = adapt ? std::min(h, t_b - t) : t_b - t;
      const double dt_min = (t_b - t) * std::ldexp(1.0, -opt_.max_halvings);
      // Error control does not refine below 1e-6 of the stage: near a loss of controllability
      // the strain rate, and with it the error estimate, grow without bound.
      const double dt_err_min = std::max(dt_min, std::min(kMinSubstep, t_b - t));
      bool sub = false, apex = false, plastic = false;
      int iters = 0, accepted = 0;
      std::string why;
      const Point start = cur_;
      const double t_start = t;
      const bool start_extrapolated = extrapolated_;
      while (t < t_b) {
        // equal sub-increments over what is left of the increment, none longer than dt
        const double left = t_b - t;
        const double m = std::ceil(left / dt * (1.0 - 1e-12));
        const bool last = m <= 1.0;
        const double tt = last ? t_b : t + left / m;
        const double used = tt - t;
        Attempt a = attempt(pl, st, cur_, tt);
        ++res.step_attempts;
        iters += a.iters;
        bool ok = a.ok;
        Point next;
        double err = 0.0;
        if (ok) {
          next = advance(pl, a, tt);
          next.eps += cur_.eps;
        }
        if (ok && adapt) {  // step doubling: the same sub-increment as two half steps
          const double tm = t + 0.5 * used;
          Attempt b1 = attempt(pl, st, cur_, tm);
          ++res.step_attempts;
          iters += b1.iters;
          ok = b1.ok;
          if (ok) {
            Point mid = advance(pl, b1, tm);
            mid.eps += cur_.eps;
            Attempt b2 = attempt(pl, st, mid, tt);
            ++res.step_attempts;
            iters += b2.iters;
            ok = b2.ok;
            if (ok) {
              Point two = advance(pl, b2, tt);
              two.eps += mid.eps;
              // error per unit of stage: the errors of a stage's sub-increments add up to
              // about tol whatever their number
              err = local_error(pl, next, two) / (tol * used);
              if (!std::isfinite(err)) err = 1e300;
              if (err > 1.0 && used > dt_err_min) {  // reject: a shorter sub-increment
                dt = std::max(used * std::max(0.2, 0.9 / err), dt_err_min);
                h = std::min(h, dt);
                sub = true;
                continue;
              }
              apex = apex || b1.r.status == Status::apex || b2.r.status == Status::apex;
              plastic = plastic || b1.r.status == Status::plastic || b2.r.status == Status::plastic;
              sub = sub || b1.r.status == Status::substepped || b2.r.status == Status::substepped;
              plain_ = two;
              next = extrapolated(pl, two, next);
              extrapolated_ = kExtrapolate;
              a.r.status = b2.r.status;
            } else {
              a.why = b2.why;
            }
          } else {
            a.why = b1.why;
          }
        }
        if (!ok && extrapolated_) {  // restart from the two half steps, not extrapolated
          cur_ = plain_;
          extrapolated_ = false;
          continue;
        }
        if (ok) {
          if (!adapt) extrapolated_ = false;
          cur_ = next;
          t = tt;
          ++accepted;
          apex = apex || a.r.status == Status::apex;
          plastic = plastic || a.r.status == Status::plastic;
          sub = sub || a.r.status == Status::substepped;
          if (adapt) {
            // first-order step: the local error grows with the square of the sub-increment,
            // the error per unit of stage in proportion to it
            const double grow = std::clamp(0.9 / std::max(err, 0.45), 0.2, 2.0);
            const double hn = std::min(h_max, used * grow);
            if (last && used < h)  // clipped to the increment's end: used says little of h
              h = std::min(h_max, grow < 1.0 ? std::min(h, hn) : std::max(h, hn));
            else
              h = hn;
            h = std::max(h, dt_err_min);
            dt = h;
          }
        } else {
          why = a.why;
          dt = 0.5 * used;
          if (adapt) h = std::min(h, dt);
          sub = true;
          if (dt < dt_min) {
            if (!adapt) break;
            // the sub-increments could not meet the controls: the increment again, from its
            // start, with the bare step law (never worse than sub-stepping off)
            adapt = false;
            cur_ = start;
            t = t_start;
            extrapolated_ = start_extrapolated;
            accepted = 0;
            dt = t_b - t;
          }
        }
      }
      res.newton_iterations += iters;
      res.sub_increments += accepted;
      sub = sub || accepted > 1;
      ++step_;
      if (t < t_b) {  // the controls cannot be met: loss of controllability
        push_row(res, si_idx, "failed", iters);
        res.failed = true;
        res.failure_is_error = !st.stop_on_failure;
        res.failure_stage = si_idx;
        res.failure_T = cur_.T;
        res.failure_t = t;
        res.failure_si = model_.suction(cur_.T);
        res.failure_ea = -cur_.eps[2];
        res.failure_eq = deviatoric_strain(cur_.eps);
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "stage %d (%s), increment %d of %d, at %.4g of the stage: %s", si_idx,
                      so.type.c_str(), inc + 1, n, t, why.c_str());
        res.failure_reason = buf;
        so.end = "failed";
        so.message = buf;
        break;
      }
      const std::string status =
          apex ? "apex" : (sub ? "substepped" : (plastic ? "plastic" : "elastic"));
      push_row(res, si_idx, status, iters);
      // stop_when
      const Row& w = res.rows.back();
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
      if (stop) {
        so.end = "stop_when";
        break;
      }
    }
    so.last_step = step_;
  }
  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

}  // namespace

std::vector<StageOutcome> not_run_outcomes(const PathSpec& spec) {
  std::vector<StageOutcome> v;
  for (size_t k = 0; k < spec.stages.size(); ++k) {
    StageOutcome so;
    so.index = int(k) + 1;
    so.type = stage_type_name(spec.stages[k].type);
    so.name = spec.stages[k].name;
    so.end = "not_run";
    v.push_back(so);
  }
  return v;
}

PathResult run_path(const PathSpec& spec, const RunOptions& opt) {
  Runner r(spec, opt);
  return r.run();
}

const std::vector<std::string>& csv_columns() {
  static const std::vector<std::string> c = {
      "stage",       "step",        "T_C",         "si",          "Sr",          "e",
      "p_star",      "p_net",       "q",           "ea",          "ev",          "eq",
      "ea_stage",    "ev_stage",    "eq_p",        "p0",          "pc",          "s0",
      "R",           "u_exc",       "sig_star_xx", "sig_star_yy", "sig_star_zz", "sig_star_xy",
      "sig_star_yz", "sig_star_zx", "eps_xx",      "eps_yy",      "eps_zz",      "eps_xy",
      "eps_yz",      "eps_zx",      "iters",       "status"};
  return c;
}

std::string rows_csv(const std::vector<Row>& rows) {
  std::ostringstream o;
  const auto& c = csv_columns();
  for (size_t i = 0; i < c.size(); ++i) o << (i ? "," : "") << c[i];
  o << "\n";
  char b[64];
  auto num = [&](double x) {
    std::snprintf(b, sizeof b, "%.12g,", x);
    o << b;
  };
  for (const Row& w : rows) {
    o << w.stage << "," << w.step << ",";
    num(w.T - kZeroCelsius);
    num(w.si);
    num(w.Sr);
    num(w.state.e);
    num(w.p_star());
    num(w.p_net());
    num(w.q());
    num(w.ea());
    num(w.ev());
    num(w.eq());
    num(w.ea_stage);
    num(w.ev_stage);
    num(w.state.eq_p);
    num(w.state.p0);
    num(w.pc);
    num(w.state.s0);
    num(w.state.R);
    if (w.has_u)
      num(w.u_exc);
    else
      o << ",";
    for (int i = 0; i < 6; ++i) num(w.state.sig[i]);
    for (int i = 0; i < 6; ++i) num(w.eps[i]);
    o << w.iters << "," << w.status << "\n";
  }
  return o.str();
}

nlohmann::json summary_json(const PathSpec& spec, const PathResult& r) {
  nlohmann::json j;
  j["path_file"] = spec.file;
  j["material"] = spec.material.name;
  nlohmann::json st = nlohmann::json::array();
  for (const StageOutcome& s : r.stages) {
    nlohmann::json x = {{"index", s.index},           {"type", s.type},           {"name", s.name},
                        {"first_step", s.first_step}, {"last_step", s.last_step}, {"end", s.end}};
    if (!s.message.empty()) x["message"] = s.message;
    st.push_back(x);
  }
  j["stages"] = st;
  j["failed"] = r.failed;
  if (r.failed) {
    j["failure"] = {{"stage", r.failure_stage},
                    {"suction_Pa", r.failure_si},
                    {"temperature_C", r.failure_T - kZeroCelsius},
                    {"axial_strain", r.failure_ea},
                    {"deviatoric_strain", r.failure_eq},
                    {"expected", !r.failure_is_error},
                    {"reason", r.failure_reason}};
  }
  j["increments"] = r.rows.empty() ? 0 : r.rows.back().step;
  j["newton_iterations"] = r.newton_iterations;
  j["sub_increments"] = r.sub_increments;
  j["wall_time_s"] = r.seconds;
  if (!r.rows.empty()) {
    const Row& w = r.rows.back();
    j["final"] = {{"p_star", w.p_star()}, {"p_net", w.p_net()}, {"q", w.q()},   {"e", w.state.e},
                  {"si", w.si},           {"ea", w.ea()},       {"ev", w.ev()}, {"p0", w.state.p0},
                  {"s0", w.state.s0},     {"R", w.state.R}};
  }
  return j;
}

}  // namespace casmf::driver
