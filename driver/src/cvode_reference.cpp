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
    const int ns = int(S.size());
    const double dSrsi = (sv.Sr + si * sv.dSr) * dsi;
    Eigen::VectorXd target(ns);
    double scale = P.p_min;
    for (int k = 0; k < ns; ++k) {
      target[k] = pl.delta[S[k]] - (S[k] < 3 ? dSrsi : 0.0);
      scale = std::max(scale, std::abs(target[k]));
    }
    bool ok = false;
    for (int it = 0; it < 40; ++it) {
      Eigen::VectorXd f(ns);
      for (int k = 0; k < ns; ++k) f[k] = r.dsig[S[k]] - target[k];
      if (f.cwiseAbs().maxCoeff() <= 1e-13 * scale) {
        ok = true;
        break;
      }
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
        ok = fm <= 1e-8 * scale;
        break;
      }
    }
    if (!ok) return false;
    o.last = d;
  }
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

}  // namespace

PathResult run_path_reference(const PathSpec& spec, const ReferenceOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const CasmfParams& P = spec.material.params;
  const CasmfModel model(P);
  PathResult res;
  double T = spec.T0;
  const double si0 = model.suction(T);
  MaterialState s =
      model.initial_state(spec.sig_star0, spec.p0, std::max(spec.s0, si0), spec.e0, si0);
  Vec6 eps = Vec6::Zero();
  const double v0 = 1.0 + spec.e0;
  auto push = [&](int stage, long step, const Vec6& e0stage, double q0, double pst0, bool und,
                  const std::string& status) {
    Row w;
    w.stage = stage;
    w.step = step;
    w.T = T;
    w.si = model.suction(T);
    w.Sr = model.saturation(w.si);
    s.e = v0 * std::exp(-volumetric_strain(eps)) - 1.0;
    s.R = std::min(model.ratio_through(s.sig, s.p0, w.si), P.subloading ? 1e300 : 1.0);
    w.state = s;
    w.eps = eps;
    const Vec6 d = eps - e0stage;
    w.ea_stage = -d[2];
    w.ev_stage = volumetric_strain(d);
    w.pc = model.pc(s.p0, w.si);
    if (und && w.si <= 0.0) {
      w.has_u = true;
      w.u_exc = (w.q() - q0) / 3.0 - (w.p_star() - pst0);
    }
    w.status = status;
    res.rows.push_back(w);
  };
  push(0, 0, eps, 0, 0, false, "elastic");
  res.stages = not_run_outcomes(spec);
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(kN, ctx), atol = N_VNew_Serial(kN, ctx);
  SUNMatrix A = SUNDenseMatrix(kN, kN, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  void* mem = CVodeCreate(CV_BDF, ctx);
  long step = 0;
  std::string cvode_message;
  for (size_t k = 0; k < spec.stages.size() && !res.failed; ++k) {
    const Stage& st = spec.stages[k];
    StageOutcome& so = res.stages[k];
    so.first_step = step + 1;
    so.end = "completed";
    const double si = model.suction(T);
    Ode o{&P, &model, plan_stage(st, net_from_star(s.sig, model.saturation(si), si), eps, T), v0};
    const Vec6 e0stage = eps;
    const double q0 = deviatoric_q(s.sig), pst0 = mean_pressure(s.sig);
    double* yp = N_VGetArrayPointer(y);
    double* ap = N_VGetArrayPointer(atol);
    for (int i = 0; i < 6; ++i) yp[i] = s.sig[i];
    yp[6] = s.p0;
    yp[7] = s.s0;
    yp[8] = s.ev_p;
    yp[9] = s.eq_p;
    yp[10] = s.ev_sp;
    for (int i = 0; i < 6; ++i) yp[11 + i] = eps[i];
    const double sscale = std::max(s.sig.cwiseAbs().maxCoeff(), 1e5);
    for (int i = 0; i < 8; ++i) ap[i] = opt.rtol * sscale;
    for (int i = 8; i < kN; ++i) ap[i] = opt.rtol * 1e-2;
    if (k == 0) {
      CVodeInit(mem, rhs, 0.0, y);
      CVodeSetLinearSolver(mem, LS, A);
      CVodeSetErrHandlerFn(mem, keep_message, &cvode_message);
    } else {
      CVodeReInit(mem, 0.0, y);
    }
    CVodeSVtolerances(mem, opt.rtol, atol);
    CVodeSetUserData(mem, &o);
    CVodeSetMaxNumSteps(mem, opt.max_steps);
    CVodeSetStopTime(mem, 1.0);
    CVodeSetMaxStep(mem, 1.0 / opt.points_per_stage);
    const int n = opt.points_per_stage;
    for (int i = 1; i <= n; ++i) {
      double tret = 0.0;
      const double tout = double(i) / n;
      const int flag = CVode(mem, tout, y, &tret, CV_NORMAL);
      yp = N_VGetArrayPointer(y);
      if (flag < 0) {  // cannot proceed: controls lost (or CVODE failed)
        double tcur = tret;
        CVodeGetCurrentTime(mem, &tcur);
        s = state_of(yp);
        impose_controls(o.plan, P, tret, s.sig);
        for (int c = 0; c < 6; ++c) eps[c] = yp[11 + c];
        T = o.plan.T_start + tret * (o.plan.T_end - o.plan.T_start);
        ++step;
        push(int(k) + 1, step, e0stage, q0, pst0, o.plan.undrained, "failed");
        res.failed = true;
        res.failure_is_error = !st.stop_on_failure;
        res.failure_stage = int(k) + 1;
        res.failure_T = T;
        res.failure_t = tret;
        res.failure_si = model.suction(T);
        res.failure_ea = -eps[2];
        res.failure_eq = deviatoric_strain(eps);
        res.failure_reason =
            (o.control_failed ? std::string("stress controls not solvable (loss of "
                                            "controllability); ")
                              : std::string()) +
            "CVODE flag " + std::to_string(flag) + " at " + std::to_string(tret) +
            " of the stage: " + cvode_message;
        so.end = "failed";
        so.message = res.failure_reason;
        break;
      }
      o.control_failed = false;  // recovered from, if it happened
      s = state_of(yp);
      impose_controls(o.plan, P, tout, s.sig);
      for (int c = 0; c < 6; ++c) eps[c] = yp[11 + c];
      T = o.plan.T_start + tout * (o.plan.T_end - o.plan.T_start);
      ++step;
      push(int(k) + 1, step, e0stage, q0, pst0, o.plan.undrained, "plastic");
    }
    so.last_step = step;
  }
  long nst = 0;
  CVodeGetNumSteps(mem, &nst);
  res.newton_iterations = nst;
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  N_VDestroy(atol);
  SUNContext_Free(&ctx);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace casmf::driver
