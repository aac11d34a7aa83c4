// Implicit (backward-Euler) return mapping of CASM-F on the reduced isotropic system, and its
// consistent tangent by implicit differentiation of the same residual (docs/casmf-model.md).
//
// The residual, its unknowns X = (p*/pref, q/pref, dlambda_m, dlambda_s) and the strain
// measures z = (de_v, s_n:de, de:de, si) are in residual.hpp. The deviatoric direction is that of
// the trial deviator s_n + 2 G de, G the step's secant shear modulus. The Jacobian dr/dX and
// dr/dz come from the chain rule in residual.hpp (checked against dual numbers in the tests), so
// they are exact for this residual. The tangent: dX/dz = -J^-1 dr/dz, then
// sigma* = -p I + (q / q_tr) s_tr is differentiated through z(eps).
//
// This file holds the model's entry points; the pieces of a step are in step.hpp
// (step_paths.cpp: predictor, elastic, apex, finish; newton.cpp: the LC return).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <type_traits>

#include "casmf/integrate.hpp"
#include "step.hpp"

namespace casmf {

const char* status_name(Status s) {
  switch (s) {
    case Status::elastic:
      return "elastic";
    case Status::plastic:
      return "plastic";
    case Status::substepped:
      return "substepped";
    case Status::apex:
      return "apex";
    case Status::failed:
      return "failed";
  }
  return "?";
}

CasmfModel::CasmfModel(const CasmfParams& p) : p_(p) {
  p_.validate();
  ln_rc_ = p_.ln_rc();
}

double CasmfModel::pc(double p0, double si) const {
  return preconsolidation_pc(p0, lambda_si(si, p_), p_);
}

double CasmfModel::ratio_through(const Vec6& sig, double p0, double si) const {
  const double ps = p_.kt * si;
  const double p = mean_pressure(sig);
  if (p + ps <= 0.0) return INFINITY;
  return subloading_ratio(p, deviatoric_q(sig), pc(p0, si), ps, p_);
}

MaterialState CasmfModel::initial_state(const Vec6& sig, double p0, double s0, double e,
                                        double si) const {
  MaterialState s;
  s.sig = sig;
  s.p0 = p0;
  s.s0 = s0;
  s.e = e;
  if (!(p0 > 0.0)) throw ParameterError("initial.p0", "expected a positive p0* (Pa)");
  if (!(e > 0.0)) throw ParameterError("initial.e0", "expected a positive void ratio (-)");
  if (!(s0 >= 0.0)) throw ParameterError("initial.s0", "expected a non-negative s0 (Pa)");
  if (!(si <= s0))
    throw ParameterError("initial.s0",
                         "expected s0 >= the initial suction si = " + std::to_string(si) +
                             " Pa (s0 is the largest suction the soil has seen)");
  const double R = ratio_through(sig, p0, si);
  if (!std::isfinite(R))
    throw ParameterError("initial", "the stress is in tension beyond ps = kt si (p* + ps <= 0)");
  if (R > 1.0 + 1e-9)
    throw ParameterError("initial", "the stress lies outside the reference yield surface (R = " +
                                        std::to_string(R) + " > 1)");
  s.R = std::min(R, 1.0);
  return s;
}

StepResult CasmfModel::integrate(const MaterialState& n, const StepInput& in,
                                 const IntegrateOptions& opt) const {
  StepResult r;  // built in place: no copy on the usual path
  integrate_into(n, in, detail::suction_terms(p_, in), opt, r);
  return r;
}

namespace {

// The sub-step k of N of a step: 1/N of its strain, its temperature or suction interpolated.
StepInput sub_step(const StepInput& in, int k, int N) {
  const double a = double(k) / N, b = double(k + 1) / N;
  StepInput sub;
  sub.deps = in.deps / N;
  sub.T_n = in.T_n + a * (in.T_np1 - in.T_n);
  sub.T_np1 = in.T_n + b * (in.T_np1 - in.T_n);
  sub.prescribed_suction = in.prescribed_suction;
  sub.si_n = in.si_n + a * (in.si_np1 - in.si_n);
  sub.si_np1 = in.si_n + b * (in.si_np1 - in.si_n);
  return sub;
}

static_assert(std::is_trivially_destructible_v<StepResult>, "results are reset in place");

// Equal bit patterns: the suction terms of a and b are then the same numbers.
bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

void CasmfModel::integrate_into(const MaterialState& n, const StepInput& in, const SuctionTerms& st,
                                const IntegrateOptions& opt, StepResult& r) const {
  integrate_once(n, in, st, opt, r);
  if (r.status != Status::failed) return;
  int iters = r.iterations;
  for (int level = 1; level <= opt.max_substep_level; ++level) {
    const int N = 1 << level;
    MaterialState s = n;
    StepResult rk;
    bool ok = true;
    for (int k = 0; k < N; ++k) {
      const StepInput sub = sub_step(in, k, N);
      rk = StepResult();
      integrate_once(s, sub, detail::suction_terms(p_, sub), opt, rk);
      iters += rk.iterations;
      if (rk.status == Status::failed) {
        ok = false;
        break;
      }
      s = rk.state;
    }
    if (ok) {
      // The tangent returned is the last sub-step's (an approximation of the step's tangent).
      rk.status = Status::substepped;
      rk.substeps = N;
      rk.iterations = iters;
      rk.step_factor = 1.0 / N;
      r = rk;
      return;
    }
  }
  r.state = n;
  r.iterations = iters;
  r.status = Status::failed;
  r.step_factor = 0.25;
}

void CasmfModel::integrate_many(const MaterialState* n, const StepInput* in, StepResult* out,
                                std::size_t count, const IntegrateOptions& opt) const {
  // The suction terms (si, Sr, lambda and their derivatives: a log, two powers and an exp for
  // the van Genuchten curve) are computed once for a run of points at the same temperature.
  SuctionTerms st;
  for (std::size_t i = 0; i < count; ++i) {
    const StepInput& x = in[i];
    const bool same = i > 0 && x.prescribed_suction == in[i - 1].prescribed_suction &&
                      (x.prescribed_suction ? same_bits(x.si_np1, in[i - 1].si_np1)
                                            : same_bits(x.T_np1, in[i - 1].T_np1));
    if (!same) st = detail::suction_terms(p_, x);
    // a fresh result in place (StepResult is trivially destructible): no temporary and copy
    StepResult* r = new (&out[i]) StepResult;
    integrate_into(n[i], x, st, opt, *r);
  }
}

void CasmfModel::integrate_once(const MaterialState& n, const StepInput& in, const SuctionTerms& st,
                                const IntegrateOptions& opt, StepResult& out) const {
  using detail::Linearised;
  const CasmfParams& P = p_;
  out.si = st.si;
  out.Sr = st.Sr;
  detail::Step s;
  detail::predict(P, ln_rc_, n, in, st, opt, s);
  detail::Ctx& c = s.c;
  if (opt.elastic_only) {
    detail::elastic_closed_form(s, out);
    out.state.R = n.R;
    return;
  }
  // Tension beyond ps in the elastic predictor.
  if (!(s.el_p + s.ps > 1e-12 * c.pref)) {
    detail::apex_return(s, false, out);
    return;
  }
  const double R_tr = subloading_ratio(s.el_p, s.q_tr, s.pc_tr, s.ps, P, c.ln_rc);
  c.lc = P.subloading ? R_tr > n.R : R_tr > 1.0;
  if (!c.lc) {
    if (c.si) {  // SI plastic alone: the multiplier of the predictor is the answer
      const double X[4] = {s.el_p / c.pref, s.q_tr / c.pref, 0.0, s.dls0};
      Linearised E;
      detail::linearise<0>(c, X, E);
      detail::finish(s, X, E, false, Status::plastic, out);
    } else {
      detail::elastic_closed_form(s, out);
    }
    out.state.R = P.subloading ? R_tr : std::min(R_tr, 1.0);
    out.step_factor = 2.0;
    return;
  }
  detail::lc_return(s, out);
}

}  // namespace casmf
