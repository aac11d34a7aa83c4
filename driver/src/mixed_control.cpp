// One (sub-)increment under mixed stress/strain control: the predictor from the last tangent,
// Newton on the stress-controlled components with the consistent tangent, and the loss of
// controllability (docs/path-files.md).
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "casmf/explicit_reference.hpp"
#include "runner.hpp"

namespace casmf::driver::detail {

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

// The first guess of a (sub-)increment from `from` to t_b: the strain-controlled components as
// prescribed, the stress-controlled ones from the last tangent and the temperature rate.
Vec6 Runner::predictor(const StagePlan& pl, const Point& from, double t_b) const {
  Vec6 guess = Vec6::Zero();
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
  return guess;
}

// One (sub-)increment from `from` to the stage fraction t_b: predictor from the last tangent,
// Newton on the stress controls, and the controllability check.
Attempt Runner::attempt(const StagePlan& pl, const Stage& st, const Point& from, double t_b) const {
  const Vec6 guess = predictor(pl, from, t_b);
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

}  // namespace casmf::driver::detail
