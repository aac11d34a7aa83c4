// Hardening of CASM-F over a step (paper eqs. 46, 48, 50; design page sections 7-8), integrated
// exponentially with v at its start value and lambda(si), Sr at the end-of-step suction.
// Volumetric strains compression-positive.
//   p0*_{n+1}        = p0*_n exp(v/(lambda0 - kappa) (Sr de_v^sp + de_v^mp))
//   s0_{n+1} + patm  = (s0_n + patm) exp(-v/(lambda(si) - kappa_s) (de_v^sp + Sr de_v^mp))
//   1 - R_{n+1}      = (1 - R_n) exp(-R0 (|de_v^mp| + de_q^mp))
#pragma once
#include <cmath>

#include "casmf/dual.hpp"
#include "casmf/parameters.hpp"
#include "casmf/relations/suction.hpp"

namespace casmf {

template <class S>
inline S harden_p0(double p0n, const S& dev_sp, const S& dev_mp, const S& Sr, double v,
                   const CasmfParams& P) {
  using std::exp;
  return p0n * exp(v / (P.lambda0 - P.kappa) * (Sr * dev_sp + dev_mp));
}

template <class S>
inline S harden_s0(double s0n, const S& dev_sp, const S& dev_mp, const S& Sr, const S& lambda,
                   double v, const CasmfParams& P) {
  using std::exp;
  return (s0n + kAtmosphere) * exp(-v / (lambda - P.kappa_s) * (dev_sp + Sr * dev_mp)) -
         kAtmosphere;
}

template <class S>
inline S evolve_R(double Rn, const S& dev_mp, const S& deq_mp, const CasmfParams& P) {
  using std::abs;
  using std::exp;
  return 1.0 - (1.0 - Rn) * exp(-P.R0 * (abs(dev_mp) + deq_mp));
}

}  // namespace casmf
