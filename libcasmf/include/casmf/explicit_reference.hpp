// The rate form of CASM-F and an independent explicit integrator of it (modified Euler with
// local error control, after Sloan, Abbo & Sheng 2001). It serves as the reference of the
// implicit return mapping in tests and error studies; it is not meant to be fast.
//
// On the subloading surface R is a function of the state, R = R(sigma*, p0*, si): the explicit
// integrator does not integrate R, it recomputes it, and the evolution law enters only through
// the consistency condition that fixes the plastic multiplier.
#pragma once
#include "casmf/integrate.hpp"

namespace casmf {

// Increments of the state for a (small) mechanical strain increment deps_m and suction increment
// dsi, from the state s at suction si with specific volume v (the model's rate form).
struct RateIncrement {
  Vec6 dsig = Vec6::Zero();
  double dp0 = 0.0, ds0 = 0.0;
  double dev_mp = 0.0, deq_mp = 0.0, dev_sp = 0.0;  // plastic strain increments (compr. +)
  bool lc = false, si = false;                      // mechanisms loading
};
RateIncrement rate_form(const CasmfParams& P, const MaterialState& s, double si, double v,
                        const Vec6& deps_m, double dsi);

struct ExplicitOptions {
  double tolerance = 1e-8;  // relative local error per sub-step
  long max_substeps = 2000000;
  double ftol = 1e-9;     // yield-surface tolerance for elastic-plastic transitions
  double min_dT = 1e-14;  // smallest pseudo-time step before giving up
};
struct ExplicitResult {
  MaterialState state;
  double si = 0.0;
  bool ok = false;
  long substeps = 0;
  long rejected = 0;
};
ExplicitResult integrate_explicit(const CasmfParams& P, const MaterialState& n, const StepInput& in,
                                  const ExplicitOptions& opt = {});

}  // namespace casmf
