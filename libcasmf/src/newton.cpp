// The LC return of the implicit return mapping: Newton with a backtracking line search on the
// reduced residual (residual.hpp), inside a loop that switches the SI mechanism and the Rowe
// corner until the active set is consistent (docs/casmf-model.md, the return mapping).
#include <algorithm>
#include <cmath>
#include <utility>

#include "lu4.hpp"
#include "step.hpp"

namespace casmf::detail {

namespace {

double residual_norm(const Linearised& e) {
  double m = 0.0;
  for (double r : e.r) {
    if (!std::isfinite(r)) return INFINITY;
    m = std::max(m, std::abs(r));
  }
  return m;
}

// Merit function of the line search: the Newton step is a descent direction of |r|^2.
double merit(const Linearised& e) {
  double m = 0.0;
  for (double r : e.r) m += r * r;
  return std::isfinite(m) ? m : INFINITY;
}

Mat4 jacobian(const Linearised& e) {
  Mat4 J;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) J(i, j) = e.gr[i][j];
  return J;
}

void record(const IntegrateOptions& opt, double v) {
  if (opt.trace && opt.trace_count && *opt.trace_count < 64) opt.trace[(*opt.trace_count)++] = v;
}

// Newton's two buffers: the accepted point and the line-search trial, swapped on acceptance.
struct Iterates {
  Linearised buf;
  Linearised* cur;
  Linearised* trial;
  double rn = 0.0, phi = 0.0;  // residual norm and merit at cur
  bool trial_full = false;     // trial linearised with dr/dz as well
};

// Backtracking along dX from X to the first point with P = p* + ps > 0, q >= 0 and a falling
// merit. On acceptance Xn, *it.trial, it.rn and it.phi hold that point. The Jacobian dr/dX at
// the solution is not needed by Newton: when the quadratic model says this step is the last one
// (rn^2 < tolerance), the trial is evaluated in values first (with dr/dz too when the tangent is
// wanted), and again with dr/dX only if Newton has to go on.
bool line_search(const Ctx& c, const double* X, const Vec4& dX, const IntegrateOptions& opt,
                 Iterates& it, double* Xn, double& min_P, bool& hit_q0) {
  const double ps = c.P->kt * c.z[3];
  const bool values_first = it.rn * it.rn < opt.tolerance;
  double alpha = 1.0;
  for (int ls = 0; ls < 20; ++ls) {
    for (int k = 0; k < 4; ++k) Xn[k] = X[k] + alpha * dX[k];
    if (c.corner) Xn[1] = 0.0;  // q = 0 exactly in the corner
    min_P = std::min(min_P, (Xn[0] * c.pref + ps) / c.pref);
    if (Xn[1] < 0.0) hit_q0 = true;
    if (Xn[0] * c.pref + ps > 0.0 && Xn[1] >= 0.0) {
      Linearised& t = *it.trial;
      it.trial_full = values_first && opt.tangent;
      if (it.trial_full)
        linearise<8>(c, Xn, t);
      else if (values_first)
        linearise<0>(c, Xn, t);
      else
        linearise<4>(c, Xn, t);
      double rnn = residual_norm(t);
      double phin = merit(t);
      if (phin < (1.0 - 2e-4 * alpha) * it.phi || rnn < opt.tolerance) {
        if (values_first && !it.trial_full && !(rnn < opt.tolerance)) {
          linearise<4>(c, Xn, t);
          rnn = residual_norm(t);
          phin = merit(t);
        }
        it.rn = rnn;
        it.phi = phin;
        record(opt, rnn);
        return true;
      }
    }
    alpha *= 0.5;
  }
  return false;
}

// Newton from X. On return E holds the values at X; *full is set when E is linearised with
// dr/dz as well (at the solution, so that the tangent need not evaluate it again).
bool newton(const Ctx& c, double* X, const IntegrateOptions& opt, int& iters, Linearised& E,
            double& min_P, bool& hit_q0, bool* full) {
  const int rows = c.si ? 4 : 3;
  Iterates it;
  it.cur = &E;
  it.trial = &it.buf;
  *full = false;
  auto done = [&](bool ok) {
    if (it.cur != &E) E = *it.cur;
    return ok;
  };
  linearise<4>(c, X, E);
  it.rn = residual_norm(E);
  it.phi = merit(E);
  record(opt, it.rn);
  for (int k = 0; k < opt.max_iterations; ++k) {
    if (it.rn < opt.tolerance) return done(true);
    const Mat4 J = jacobian(*it.cur);
    Vec4 rhs;
    for (int i = 0; i < 4; ++i) rhs[i] = -it.cur->r[i];
    Lu4 lu;
    if (!lu.factor(J, rows)) return done(false);
    const Vec4 dX = lu.solve(rhs);
    if (!dX.allFinite()) return done(false);
    double Xn[4];
    const bool accepted = line_search(c, X, dX, opt, it, Xn, min_P, hit_q0);
    ++iters;
    if (!accepted) return done(false);
    for (int j = 0; j < 4; ++j) X[j] = Xn[j];
    std::swap(it.cur, it.trial);
    *full = it.trial_full;
  }
  return done(it.rn < opt.tolerance);
}

// The regime of the small-surface return: a surface (pc + ps at the trial) below the stiffness
// floor p_min, i.e. a soil that has lost its preconsolidation (a thawed, loosened point). Larger
// surfaces keep the failure and the sub-stepping, so that a step that is merely too large is
// still reported as such (a host then cuts it).
bool small_surface(const Step& s) {
  return s.pc_tr + s.ps < s.c.P->p_min;
}

enum class Pass { consistent, again, ended };  // ended: out holds an apex or failed step

// After one Newton solve: whether its active set (SI mechanism, Rowe corner) is consistent
// (multiplier >= 0, surface <= 0, complementarity), and if not the next one to try.
Pass check_active_set(Step& s, bool ok, bool hit_q0, double min_P, int iters, double* X,
                      const double* X_tr, const Linearised& E, StepResult& out) {
  Ctx& c = s.c;
  if (!ok && hit_q0 && !c.corner) {
    // the deviator wants to pass through zero: solve again with the corner active
    c.corner = true;
    for (int k = 0; k < 4; ++k) X[k] = X_tr[k];
    X[1] = 0.0;
    return Pass::again;
  }
  if (!ok) {
    out.iterations = iters;
    // Newton driven towards P = 0: the step collapses onto the apex (for example, segregation
    // heave unloading a lightly stressed, dilating sample).
    if (min_P < 1e-3 && apex_return(s, true, out)) return Pass::ended;
    // A compacting step onto a surface too small for the scaled unknowns: the same residual
    // solved in ln P.
    if (!(small_surface(s) && small_surface_return(s, out))) out.status = Status::failed;
    return Pass::ended;
  }
  if (c.si && X[3] < 0.0) {
    c.si = false;
    X[3] = 0.0;
    return Pass::again;
  }
  if (!c.si && s.si1 > 0.0 && s0_value(c, E) < s.si1) {
    c.si = true;
    return Pass::again;
  }
  if (c.corner && s.q_tr > 0.0) {
    // the corner is consistent only if the flow rule can supply the deviatoric plastic strain
    const FlowDirection<double> f = lc_flow(0.0, E.p + s.ps, *c.P);
    if (E.deq_mp > X[2] * f.m_q * (1.0 + 1e-9) + 1e-300) {
      // not in the corner after all: restart the regular return from the corner solution,
      // with the small positive q that its multiplier implies
      c.corner = false;
      X[1] = std::max(s.q_tr - 3.0 * E.G * X[2] * f.m_q, 0.0) / c.pref;
      return Pass::again;
    }
  }
  return Pass::consistent;
}

}  // namespace

void lc_return(Step& s, StepResult& out) {
  Ctx& c = s.c;
  int iters = 0;
  bool full = false;
  double min_P = INFINITY;
  c.corner = !(s.q_tr > 0.0);
  double X[4] = {s.el_p / c.pref, s.q_tr / c.pref, 0.0, s.dls0};
  const double X_tr[4] = {X[0], X[1], X[2], X[3]};
  Linearised E;
  bool consistent = false;
  for (int pass = 0; pass < 6 && !consistent; ++pass) {
    bool hit_q0 = false;
    const bool ok = newton(c, X, *s.opt, iters, E, min_P, hit_q0, &full);
    const Pass next = check_active_set(s, ok, hit_q0, min_P, iters, X, X_tr, E, out);
    if (next == Pass::ended) return;
    consistent = next == Pass::consistent;
  }
  out.iterations = iters;
  // no consistent active set in six passes (the Rowe corner switching back and forth), or a
  // solution with a negative multiplier: not an answer of the model
  if (!consistent || !(X[2] >= 0.0) || !(E.R > 0.0)) {
    if (!(small_surface(s) && small_surface_return(s, out))) out.status = Status::failed;
    return;
  }
  finish(s, X, E, full, Status::plastic, out);
  out.state.R = E.R;
  out.step_factor = iters <= 4 ? 1.5 : (iters <= 8 ? 1.0 : 0.7);
}

}  // namespace casmf::detail
