// The flat parameter array shared by the C interface and the UMAT (PROPS), and the flat state
// array of the C interface. Layouts: docs/c-api.md ("Flat parameter array") and docs/umat.md.
#pragma once
#include <array>
#include <string>

#include "casmf/integrate.hpp"
#include "casmf/parameters.hpp"
#include "casmf/state_array.hpp"

namespace casmf::flat {

inline constexpr int kNProps = 34;
inline constexpr int kNState = kStateArraySize;

// What the flat array holds beyond the model parameters (entries 31..34).
struct Extras {
  int temperature_unit = 0;             // 0: kelvin, 1: degrees Celsius (UMAT TEMP only)
  double p0 = 0.0, s0 = 0.0, e0 = 0.0;  // initial-state defaults, 0 = none
};

// Name and unit of entry i (1-based), e.g. "kappa (-)".
std::string entry_name(int i);

// Parses and validates; throws ParameterError whose key is "PROPS(i) name".
CasmfParams params_from_flat(const double* props, Extras* extras = nullptr);
void params_to_flat(const CasmfParams& p, const Extras& extras, double* props);

// Flat state: sig xx yy zz xy yz zx, p0, s0, R, e, ev_p, eq_p, ev_sp.
void state_to_flat(const MaterialState& s, double* v);
// Throws ParameterError("state[i] name", ...) on a value that breaks a rule.
MaterialState state_from_flat(const double* v);

}  // namespace casmf::flat
