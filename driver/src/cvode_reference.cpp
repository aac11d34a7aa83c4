#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/QR>
#include <chrono>
#include <cmath>
#include <string>

#include "casmf/driver/reference.hpp"
#include "casmf/explicit_reference.hpp"

namespace casmf::driver {

namespace {

constexpr int kN = 17;  // sig(6), p0, s0, ev_p, eq_p, ev_sp, eps(6)

struct Ode {
  const CasmfParams* P;
  const CasmfModel* model;
  StagePlan plan;
  double v0;                 // specific volume at zero strain
  Vec6 last = Vec6::Zero();  // last strain rate (initial guess of the control solve)
  bool control_failed = false;
};

MaterialState state_of(const double* y) {
  MaterialState s;
  for (int i = 0; i < 6; ++i) s.sig[i] = y[i];
  s.p0 = y[6];
  s.s0 = y[7];
  s.ev_p = y[8];
  s.eq_p = y[9];
  s.ev_sp = y[10];
  return s;
}

// Solid-phase stress of the stress-controlled components at pseudo-time t of the stage.
void impose_controls(const StagePlan& pl, const CasmfParams& P, double t, Vec6& sig) {
  const double si = P.sfcc.cc.suction(pl.T_start + t * (pl.T_end - pl.T_start));
  const double Srsi = P.sfcc.from_suction(si).Sr * si;
  for (int i = 0; i < 6; ++i)
    if (pl.mode[i] == Mode::stress) sig[i] = pl.start[i] + t * pl.delta[i] - (i < 3 ? Srsi : 0.0);
}

// The strain rates of the stress-controlled components S that give the prescribed net stress
// rates (dSrsi: the rate of Sr si), by Newton with a finite-difference Jacobian on eval(d), the
// rates of the model for strain rate d; d and r hold the solution. False when it does not converge.
template <class Eval>
bool solve_controls(const CasmfParams& P, const StagePlan& pl, const std::vector<int>& S,
                    double dSrsi, const Eval& eval, Vec6& d, RateIncrement& r) {
  const int ns = int(S.size());
  Eigen::VectorXd target(ns);
  double scale = P.p_min;
  for (int k = 0; k < ns; ++k) {
    target[k] = pl.delta[S[k]] - (S[k] < 3 ? dSrsi : 0.0);
    scale = std::max(scale, std::abs(target[k]));
  }
  for (int it = 0; it < 40; ++it) {
    Eigen::VectorXd f(ns);
    for (int k = 0; k < ns; ++k) f[k] = r.dsig[S[k]] - target[k];
    if (f.cwiseAbs().maxCoeff() <= 1e-13 * scale) return true;
    // continuum tangent by linearity of rate_form within the loading branch of d
    Eigen::MatrixXd J(ns, ns);
    const double h = 1e-7 * std::max(d.cwiseAbs().maxCoeff(), 1e-9);
    for (int l = 0; l < ns; ++l) {
      Vec6 dp = d;
      dp[S[l]] += h;
      const RateIncrement rp = eval(dp);
      for (int k = 0; k < ns; ++k) J(k, l) = (rp.dsig[S[k]] - r.dsig[S[k]]) / h;
    }
    // minimum-norm step: at the vertex of the Rowe potential J has no deviatoric block
    const Eigen::VectorXd dx = J.completeOrthogonalDecomposition().solve(f);
    if (!dx.allFinite()) return false;
    for (int k = 0; k < ns; ++k) d[S[k]] -= dx[k];
    r = eval(d);
    // rate_form is linear in d within a loading branch: once the Newton step is at round-off
    // level the residual is as small as the cancellation in dsig allows
    if (dx.cwiseAbs().maxCoeff() <= 1e-13 * std::max(d.cwiseAbs().maxCoeff(), 1e-300)) {
      double fm = 0.0;
      for (int k = 0; k < ns; ++k) fm = std::max(fm, std::abs(r.dsig[S[k]] - target[k]));
      return fm <= 1e-8 * scale;
    }
  }
  return false;
}

// The ODE's right-hand side from the model's rates r at strain rate d; false if not finite.
bool store_rates(const RateIncrement& r, const Vec6& d, double* yd) {
  for (int i = 0; i < 6; ++i) yd[i] = r.dsig[i];
  yd[6] = r.dp0;
  yd[7] = r.ds0;
  yd[8] = r.dev_mp + r.dev_sp;
  yd[9] = r.deq_mp;
  yd[10] = r.dev_sp;
  for (int i = 0; i < 6; ++i) yd[11 + i] = d[i];
  for (int i = 0; i < kN; ++i)
    if (!std::isfinite(yd[i])) return false;
  return true;
}

// Rates at pseudo-time t of the stage; false when the stress controls cannot be solved.
bool rates(Ode& o, double t, const double* y, double* yd) {
  const CasmfParams& P = *o.P;
  const StagePlan& pl = o.plan;
  const double dT = pl.T_end - pl.T_start;
  const double T = pl.T_start + t * dT;
  const double si = P.sfcc.cc.suction(T);
  const double dsi = P.sfcc.cc.dsuction_dT(T) * dT;
  const SaturationValue sv = P.sfcc.from_suction(si);
  Vec6 eps;
  for (int i = 0; i < 6; ++i) eps[i] = y[11 + i];
  const double v = o.v0 * std::exp(-volumetric_strain(eps));
  MaterialState s = state_of(y);
  s.e = v - 1.0;
  // The stress-controlled components are known functions of t: use them, not their integrated
  // values, whose drift would otherwise grow a spurious q on an isotropic path (and rate_form
  // switches to the Rowe vertex flow as soon as q exceeds round-off).
  impose_controls(pl, P, t, s.sig);
  // SI active (s0 follows si): the integrated s0 drifts from si by the integration error, which
  // would switch the mechanism off and on; within 1e-6 relative, s0 is taken equal to si.
  if (dsi > 0.0 && si > 0.0 && s.s0 > si && s.s0 < si * (1.0 + 1e-6)) s.s0 = si;
  const Vec6 thermal = (P.alpha_T / 3.0) * dT * identity6();
  std::vector<int> S;
  Vec6 d = Vec6::Zero();
  for (int i = 0; i < 6; ++i) {
    if (pl.mode[i] == Mode::stress) {
      S.push_back(i);
      d[i] = o.last[i];
    } else {
      d[i] = pl.delta[i];
    }
  }
  auto eval = [&](const Vec6& de) { return rate_form(P, s, si, v, de - thermal, dsi); };
  RateIncrement r = eval(d);
  if (!S.empty()) {
    if (!solve_controls(P, pl, S, (sv.Sr + si * sv.dSr) * dsi, eval, d, r)) return false;
    o.last = d;
  }
  return store_rates(r, d, yd);
}

int rhs(sunrealtype t, N_Vector y, N_Vector yd, void* user) {
  Ode& o = *static_cast<Ode*>(user);
  if (!rates(o, t, N_VGetArrayPointer(y), N_VGetArrayPointer(yd))) {
    o.control_failed = true;
    return 1;  // recoverable: CVODE retries with a smaller step
  }
  return 0;
}

// CVODE's messages are kept (the last one goes into the failure reason), not printed: the end of
// a stage at a loss of controllability is an expected outcome.
void keep_message(int code, const char*, const char*, char* msg, void* data) {
  if (code < 0 || code == CV_WARNING) *static_cast<std::string*>(data) = msg;
}

// CVODE's objects for a path (BDF, dense Newton), freed on every way out.
struct Cvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, atol = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  std::string message;  // CVODE's last message
  Cvode() {
    SUNContext_Create(nullptr, &ctx);
    y = N_VNew_Serial(kN, ctx);
    atol = N_VNew_Serial(kN, ctx);
    A = SUNDenseMatrix(kN, kN, ctx);
    LS = SUNLinSol_Dense(y, A, ctx);
    mem = CVodeCreate(CV_BDF, ctx);
  }
  ~Cvode() {
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(y);
    N_VDestroy(atol);
    SUNContext_Free(&ctx);
  }
  Cvode(const Cvode&) = delete;
  Cvode& operator=(const Cvode&) = delete;
};

// The stage's start, for the rows' stage strains and excess pore pressure.
struct StageStart {
  Vec6 eps = Vec6::Zero();
  double q = 0.0, p_star = 0.0;
  bool undrained = false;
};

class ReferenceRun {
 public:
  ReferenceRun(const PathSpec& spec, const ReferenceOptions& opt)
      : spec_(spec), opt_(opt), P_(spec.material.params), model_(P_) {}
  PathResult run();

 private:
  void push(int stage, const StageStart& b, const std::string& status);
  void start_stage(std::size_t k, Ode& o);
  void run_stage(std::size_t k);
  void take(const Ode& o, double t);
  void record_failure(std::size_t k, const Ode& o, double tret, int flag);

  const PathSpec& spec_;
  const ReferenceOptions& opt_;
  const CasmfParams& P_;
  const CasmfModel model_;
  PathResult res_;
  double T_ = 0.0;
  MaterialState s_;
  Vec6 eps_ = Vec6::Zero();
  double v0_ = 1.0;
  long step_ = 0;
  Cvode cv_;
};

void ReferenceRun::push(int stage, const StageStart& b, const std::string& status) {
  Row w;
  w.stage = stage;
  w.step = step_;
  w.T = T_;
  w.si = model_.suction(T_);
  w.Sr = model_.saturation(w.si);
  s_.e = v0_ * std::exp(-volumetric_strain(eps_)) - 1.0;
  s_.R = std::min(model_.ratio_through(s_.sig, s_.p0, w.si), P_.subloading ? 1e300 : 1.0);
  w.state = s_;
  w.eps = eps_;
  const Vec6 d = eps_ - b.eps;
  w.ea_stage = -d[2];
  w.ev_stage = volumetric_strain(d);
  w.pc = model_.pc(s_.p0, w.si);
  if (b.undrained && w.si <= 0.0) {
    w.has_u = true;
    w.u_exc = (w.q() - b.q) / 3.0 - (w.p_star() - b.p_star);
  }
  w.status = status;
  res_.rows.push_back(w);
}

PathResult ReferenceRun::run() {
  const auto t0 = std::chrono::steady_clock::now();
  T_ = spec_.T0;
  const double si0 = model_.suction(T_);
  s_ = model_.initial_state(spec_.sig_star0, spec_.p0, std::max(spec_.s0, si0), spec_.e0, si0);
  v0_ = 1.0 + spec_.e0;
  push(0, StageStart{eps_, 0, 0, false}, "elastic");
  res_.stages = not_run_outcomes(spec_);
  for (size_t k = 0; k < spec_.stages.size() && !res_.failed; ++k) run_stage(k);
  long nst = 0;
  CVodeGetNumSteps(cv_.mem, &nst);
  res_.newton_iterations = nst;
  res_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res_;
}

// The state vector and tolerances at the stage's start; CVODE (re)started on them.
void ReferenceRun::start_stage(std::size_t k, Ode& o) {
  double* yp = N_VGetArrayPointer(cv_.y);
  double* ap = N_VGetArrayPointer(cv_.atol);
  for (int i = 0; i < 6; ++i) yp[i] = s_.sig[i];
  yp[6] = s_.p0;
  yp[7] = s_.s0;
  yp[8] = s_.ev_p;
  yp[9] = s_.eq_p;
  yp[10] = s_.ev_sp;
  for (int i = 0; i < 6; ++i) yp[11 + i] = eps_[i];
  const double sscale = std::max(s_.sig.cwiseAbs().maxCoeff(), 1e5);
  for (int i = 0; i < 8; ++i) ap[i] = opt_.rtol * sscale;
  for (int i = 8; i < kN; ++i) ap[i] = opt_.rtol * 1e-2;
  if (k == 0) {
    CVodeInit(cv_.mem, rhs, 0.0, cv_.y);
    CVodeSetLinearSolver(cv_.mem, cv_.LS, cv_.A);
    CVodeSetErrHandlerFn(cv_.mem, keep_message, &cv_.message);
  } else {
    CVodeReInit(cv_.mem, 0.0, cv_.y);
  }
  CVodeSVtolerances(cv_.mem, opt_.rtol, cv_.atol);
  CVodeSetUserData(cv_.mem, &o);
  CVodeSetMaxNumSteps(cv_.mem, opt_.max_steps);
  CVodeSetStopTime(cv_.mem, 1.0);
  CVodeSetMaxStep(cv_.mem, 1.0 / opt_.points_per_stage);
}

// The state at stage fraction t from CVODE's solution, the stress controls imposed exactly.
void ReferenceRun::take(const Ode& o, double t) {
  const double* yp = N_VGetArrayPointer(cv_.y);
  s_ = state_of(yp);
  impose_controls(o.plan, P_, t, s_.sig);
  for (int c = 0; c < 6; ++c) eps_[c] = yp[11 + c];
  T_ = o.plan.T_start + t * (o.plan.T_end - o.plan.T_start);
}

void ReferenceRun::record_failure(std::size_t k, const Ode& o, double tret, int flag) {
  const Stage& st = spec_.stages[k];
  StageOutcome& so = res_.stages[k];
  res_.failed = true;
  res_.failure_is_error = !st.stop_on_failure;
  res_.failure_stage = int(k) + 1;
  res_.failure_T = T_;
  res_.failure_t = tret;
  res_.failure_si = model_.suction(T_);
  res_.failure_ea = -eps_[2];
  res_.failure_eq = deviatoric_strain(eps_);
  res_.failure_reason = (o.control_failed ? std::string("stress controls not solvable (loss of "
                                                        "controllability); ")
                                          : std::string()) +
                        "CVODE flag " + std::to_string(flag) + " at " + std::to_string(tret) +
                        " of the stage: " + cv_.message;
  so.end = "failed";
  so.message = res_.failure_reason;
}

void ReferenceRun::run_stage(std::size_t k) {
  const Stage& st = spec_.stages[k];
  StageOutcome& so = res_.stages[k];
  so.first_step = step_ + 1;
  so.end = "completed";
  const double si = model_.suction(T_);
  Ode o{&P_, &model_, plan_stage(st, net_from_star(s_.sig, model_.saturation(si), si), eps_, T_),
        v0_};
  const StageStart b{eps_, deviatoric_q(s_.sig), mean_pressure(s_.sig), o.plan.undrained};
  start_stage(k, o);
  const int n = opt_.points_per_stage;
  for (int i = 1; i <= n; ++i) {
    double tret = 0.0;
    const double tout = double(i) / n;
    const int flag = CVode(cv_.mem, tout, cv_.y, &tret, CV_NORMAL);
    if (flag < 0) {  // cannot proceed: controls lost (or CVODE failed)
      double tcur = tret;
      CVodeGetCurrentTime(cv_.mem, &tcur);
      take(o, tret);
      ++step_;
      push(int(k) + 1, b, "failed");
      record_failure(k, o, tret, flag);
      break;
    }
    o.control_failed = false;  // recovered from, if it happened
    take(o, tout);
    ++step_;
    push(int(k) + 1, b, "plastic");
  }
  so.last_step = step_;
}

}  // namespace

PathResult run_path_reference(const PathSpec& spec, const ReferenceOptions& opt) {
  ReferenceRun r(spec, opt);
  return r.run();
}

}  // namespace casmf::driver
