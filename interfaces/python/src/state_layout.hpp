// The material state as a numpy vector of 13 entries (docs/python.md, "States"), in the one
// flat layout of casmf/state_array.hpp. The order is that of casmf.STATE_FIELDS.
#pragma once
#include "casmf/state_array.hpp"

namespace casmf::python {

inline constexpr int kStateSize = kStateArraySize;
inline void state_to(const MaterialState& s, double* v) {
  state_to_array(s, v);
}
inline MaterialState state_from(const double* v) {
  return state_from_array(v);
}
inline const char* const* const kStateFields = kStateArrayNames;

}  // namespace casmf::python
