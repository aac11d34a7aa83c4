// Yield surfaces of CASM-F (paper eqs. 41-43, 47, 49; design page section 5).
//   ps = kt si,  P = p* + ps,  eta_bar = q / (M P)
//   lambda(si) = lambda0 [(1 - r) exp(-beta si) + r]
//   pc(si) = Pr (p0*/Pr)^((lambda0 - kappa)/(lambda(si) - kappa))
//   reference surface  F   = eta_bar^nc + ln(P / (pc + ps)) / ln rc
//   subloading surface F_R = eta_bar^nc + ln(P / (R (pc + ps))) / ln rc   ("apex" form)
//                      F_R = eta_bar^nc + ln(P / (R pc + ps)) / ln rc     ("literal", eq. 49)
//   SI surface         Fs  = si - s0
#pragma once
#include <cmath>

#include "casmf/dual.hpp"
#include "casmf/parameters.hpp"

namespace casmf {

// lambda(si) with its derivative carried by S.
template <class S>
inline S lambda_si(const S& si, const CasmfParams& P) {
  using std::exp;
  return P.lambda0 * ((1.0 - P.r) * exp(-P.beta * si) + P.r);
}

template <class S>
inline S preconsolidation_pc(const S& p0, const S& lambda, const CasmfParams& P) {
  using std::exp;
  using std::log;
  return P.Pr * exp((P.lambda0 - P.kappa) / (lambda - P.kappa) * log(p0 / P.Pr));
}

// eta_bar^nc.
template <class S>
inline S eta_bar_pow(const S& q, const S& Pt, const CasmfParams& P) {
  using std::pow;
  const S eb = q / (P.M * Pt);
  if (P.nc == 1.0) return eb;
  if (P.nc == 2.0) return eb * eb;
  return pow(eb, P.nc);
}

// Subloading yield function F_R (R = 1 gives the reference surface).
template <class S>
inline S yield_function(const S& p, const S& q, const S& pc, const S& ps, const S& R,
                        const CasmfParams& P) {
  using std::log;
  const S Pt = p + ps;
  const S size = P.subloading_form == SubloadingForm::apex ? R * (pc + ps) : R * pc + ps;
  return eta_bar_pow(q, Pt, P) + log(Pt / size) / P.ln_rc();
}

// The R for which the subloading surface passes through (p, q); P = p + ps > 0 required.
// ln_rc = ln(rc), given by callers that hold it.
inline double subloading_ratio(double p, double q, double pc, double ps, const CasmfParams& P,
                               double ln_rc) {
  const double Pt = p + ps;
  const double g = Pt * std::exp(ln_rc * eta_bar_pow(q, Pt, P));
  return P.subloading_form == SubloadingForm::apex ? g / (pc + ps) : (g - ps) / pc;
}
inline double subloading_ratio(double p, double q, double pc, double ps, const CasmfParams& P) {
  return subloading_ratio(p, q, pc, ps, P, P.ln_rc());
}

}  // namespace casmf
