// The material state as one flat array of 13 numbers, the layout that the C interface
// (casmf_state_get/set), the UMAT's STATEV 1-13 and the Python module share (docs/c-api.md):
// sig*_xx, yy, zz, xy, yz, zx (Pa, tension-positive, tensor shear), p0*, s0, R, e, ev_p, eq_p,
// ev_sp. No validation here; the interfaces check the values they are handed.
#pragma once
#include "casmf/integrate.hpp"

namespace casmf {

inline constexpr int kStateArraySize = 13;

inline constexpr const char* kStateArrayNames[kStateArraySize] = {
    "sig_xx", "sig_yy", "sig_zz", "sig_xy", "sig_yz", "sig_zx", "p0",
    "s0",     "R",      "e",      "ev_p",   "eq_p",   "ev_sp"};

inline void state_to_array(const MaterialState& s, double* v) {
  for (int i = 0; i < 6; ++i) v[i] = s.sig[i];
  v[6] = s.p0;
  v[7] = s.s0;
  v[8] = s.R;
  v[9] = s.e;
  v[10] = s.ev_p;
  v[11] = s.eq_p;
  v[12] = s.ev_sp;
}

inline MaterialState state_from_array(const double* v) {
  MaterialState s;
  for (int i = 0; i < 6; ++i) s.sig[i] = v[i];
  s.p0 = v[6];
  s.s0 = v[7];
  s.R = v[8];
  s.e = v[9];
  s.ev_p = v[10];
  s.eq_p = v[11];
  s.ev_sp = v[12];
  return s;
}

}  // namespace casmf
