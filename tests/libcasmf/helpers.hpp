// Shared fixtures of the libcasmf tests: the paper's parameter sets and finite differences.
#pragma once
#include <string>

#include "casmf/integrate.hpp"
#include "casmf/io/material.hpp"

namespace casmf::test {

inline Material table(const std::string& name) {
  return load_material(std::string(CASMF_DATA_DIR) + "/params/" + name + ".json");
}

inline Vec6 voigt(double xx, double yy, double zz, double xy = 0, double yz = 0, double zx = 0) {
  Vec6 v;
  v << xx, yy, zz, xy, yz, zx;
  return v;
}

// A step at prescribed suction, from si0 to si1 (si1 = si0 if omitted).
inline StepInput at_suction(const Vec6& d, double si0, double si1 = -1.0) {
  StepInput in;
  in.deps = d;
  in.prescribed_suction = true;
  in.si_n = si0;
  in.si_np1 = si1 < 0.0 ? si0 : si1;
  return in;
}

// Central finite differences of the integrator with respect to the total strain increment.
inline Mat6 fd_tangent(const CasmfModel& m, const MaterialState& s, const StepInput& in,
                       double h = 1e-7) {
  IntegrateOptions o;
  o.tangent = false;
  o.tolerance = 1e-12;
  Mat6 C;
  for (int j = 0; j < 6; ++j) {
    StepInput a = in, b = in;
    a.deps[j] += h;
    b.deps[j] -= h;
    C.col(j) = (m.integrate(s, a, o).state.sig - m.integrate(s, b, o).state.sig) / (2 * h);
  }
  return C;
}

inline Vec6 fd_dsi(const CasmfModel& m, const MaterialState& s, const StepInput& in, double h) {
  IntegrateOptions o;
  o.tangent = false;
  o.tolerance = 1e-12;
  StepInput a = in, b = in;
  a.si_np1 += h;
  b.si_np1 -= h;
  return (m.integrate(s, a, o).state.sig - m.integrate(s, b, o).state.sig) / (2 * h);
}

inline double rel_err(const Mat6& A, const Mat6& B) {
  return (A - B).cwiseAbs().maxCoeff() / B.cwiseAbs().maxCoeff();
}

// Runs n strain increments from s and returns the final state.
inline MaterialState run(const CasmfModel& m, MaterialState s, const Vec6& d, int n,
                         double T = 273.15) {
  StepInput in;
  in.deps = d;
  in.T_n = in.T_np1 = T;
  for (int k = 0; k < n; ++k) s = m.integrate(s, in).state;
  return s;
}

}  // namespace casmf::test
