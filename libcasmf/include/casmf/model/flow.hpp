// Plastic flow directions of the LC mechanism (paper eqs. 39, 44, 45; design page section 6).
// The plastic strain increment is d_eps_v^mp = dlambda m_v, d_eps_q^mp = dlambda m_q.
//   Rowe:       m_v = D = 9 (M - eta) / (9 + 3M - 2 M eta),  m_q = 1,  eta = q / (p* + ps),
//               eta capped at 0.9 (9 + 3M)/(2M) where D's denominator vanishes.
//   associated: the yield function scaled by P: m_v = P dF/dp = 1/ln rc - nc eta_bar^nc,
//               m_q = P dF/dq = nc eta_bar^(nc-1) / M (smooth at q = 0 for nc > 1).
// The SI mechanism is associated with Fs = si - s0: d_eps_v^sp = -dlambda_s (expansion).
#pragma once
#include <algorithm>
#include <cmath>

#include "casmf/model/yield.hpp"

namespace casmf {

inline double rowe_eta_cap(const CasmfParams& P) {
  return 0.9 * (9.0 + 3.0 * P.M) / (2.0 * P.M);
}

template <class S>
struct FlowDirection {
  S m_v;
  S m_q;
};

template <class S>
inline FlowDirection<S> lc_flow(const S& q, const S& Pt, const CasmfParams& P) {
  using std::pow;
  if (P.flow_rule == FlowRule::rowe) {
    S eta = q / Pt;
    const double cap = rowe_eta_cap(P);
    if (value(eta) > cap) eta = S(cap);
    return {9.0 * (P.M - eta) / (9.0 + 3.0 * P.M - 2.0 * P.M * eta), S(1.0)};
  }
  const S eb = q / (P.M * Pt);
  const S ebn = eta_bar_pow(q, Pt, P);
  const S ebn1 = P.nc == 1.0 ? S(1.0) : pow(eb, P.nc - 1.0);
  return {1.0 / P.ln_rc() - P.nc * ebn, P.nc * ebn1 / P.M};
}

}  // namespace casmf
