#include "flat.hpp"

#include <cmath>
#include <cstdio>

namespace casmf::flat {

namespace {

struct Entry {
  const char* name;  // as in material files where one exists
  const char* unit;
};

// 1-based entry i is kEntries[i - 1]; docs/c-api.md has the same table.
constexpr Entry kEntries[kNProps] = {
    {"lambda0", "-"},
    {"kappa", "-"},
    {"kappa_s", "-"},
    {"Ki", "Pa"},
    {"nu", "-"},
    {"M", "-"},
    {"kt", "-"},
    {"r", "-"},
    {"beta", "1/Pa"},
    {"Pr", "Pa"},
    {"rc", "-"},
    {"nc", "-"},
    {"R0", "-"},
    {"subloading", "0 or 1"},
    {"flow_rule", "0 rowe, 1 associated"},
    {"subloading_form", "0 apex, 1 literal"},
    {"p_min", "Pa"},
    {"alpha_T", "1/K"},
    {"Tf", "K"},
    {"Lf", "J/kg"},
    {"rho_i", "kg/m^3"},
    {"sfcc.type", "0 van_genuchten, 1 fixed, 2 exponential, 3 linear"},
    {"sfcc.ga", "1/Pa"},
    {"sfcc.gn", "-"},
    {"sfcc.gc", "-"},
    {"sfcc.Simax", "-"},
    {"sfcc.Sr", "-"},
    {"sfcc.W", "K"},
    {"sfcc.Tm", "K"},
    {"sfcc.Sres", "-"},
    {"temperature_unit", "0 kelvin, 1 degC"},
    {"initial.p0", "Pa"},
    {"initial.s0", "Pa"},
    {"initial.e0", "-"}};

std::string key_of(int i) {
  return "PROPS(" + std::to_string(i) + ") " + kEntries[i - 1].name;
}

std::string num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", x);
  return b;
}

// An integer code in [0, n): the entry must hold exactly one of those values.
int code(const double* props, int i, int n) {
  const double x = props[i - 1];
  for (int k = 0; k < n; ++k)
    if (x == double(k)) return k;
  throw ParameterError(
      key_of(i), std::string("expected one of ") + kEntries[i - 1].unit + " (got " + num(x) + ")");
}

// The flat index of a key named by CasmfParams::validate (material-file names).
int index_of_validate_key(const std::string& k) {
  if (k == "Tf_C") return 19;
  if (k == "sfcc.Tm_C") return 29;
  for (int i = 1; i <= kNProps; ++i)
    if (k == kEntries[i - 1].name) return i;
  return 0;
}

}  // namespace

std::string entry_name(int i) {
  if (i < 1 || i > kNProps) return "PROPS(" + std::to_string(i) + ")";
  return key_of(i) + " (" + kEntries[i - 1].unit + ")";
}

CasmfParams params_from_flat(const double* v, Extras* extras) {
  for (int i = 1; i <= kNProps; ++i)
    if (!std::isfinite(v[i - 1]))
      throw ParameterError(key_of(i), std::string("expected a finite number (") +
                                          kEntries[i - 1].unit + "), got " + num(v[i - 1]));
  CasmfParams p;
  p.lambda0 = v[0];
  p.kappa = v[1];
  p.kappa_s = v[2];
  p.Ki = v[3];
  p.nu = v[4];
  p.M = v[5];
  p.kt = v[6];
  p.r = v[7];
  p.beta = v[8];
  p.Pr = v[9];
  p.rc = v[10];
  p.nc = v[11];
  p.R0 = v[12];
  p.subloading = code(v, 14, 2) == 1;
  p.flow_rule = code(v, 15, 2) == 0 ? FlowRule::rowe : FlowRule::associated;
  p.subloading_form = code(v, 16, 2) == 0 ? SubloadingForm::apex : SubloadingForm::literal;
  p.p_min = v[16];
  p.alpha_T = v[17];
  p.sfcc.cc.Tf = v[18];
  p.sfcc.cc.Lf = v[19];
  p.sfcc.cc.rho_i = v[20];
  constexpr SfccType types[4] = {SfccType::van_genuchten, SfccType::fixed, SfccType::exponential,
                                 SfccType::linear};
  p.sfcc.type = types[code(v, 22, 4)];
  p.sfcc.ga = v[22];
  p.sfcc.gn = v[23];
  p.sfcc.gc = v[24];
  p.sfcc.Simax = v[25];
  p.sfcc.Sr_fixed = v[26];
  p.sfcc.W = v[27];
  p.sfcc.Tm = v[28];
  p.sfcc.Sres = v[29];
  Extras x;
  x.temperature_unit = code(v, 31, 2);
  x.p0 = v[31];
  x.s0 = v[32];
  x.e0 = v[33];
  if (x.p0 < 0.0) throw ParameterError(key_of(32), "expected p0* >= 0 (Pa; 0 = none)");
  if (x.s0 < 0.0) throw ParameterError(key_of(33), "expected s0 >= 0 (Pa)");
  if (x.e0 < 0.0) throw ParameterError(key_of(34), "expected e0 >= 0 (-; 0 = none)");
  try {
    p.validate();
  } catch (const ParameterError& e) {
    const int i = index_of_validate_key(e.key());
    std::string what = e.what();
    what = what.substr(e.key().size() + 2);  // the text after "key: "
    if (i == 19 || i == 29) what += " [the flat array holds kelvin]";
    throw ParameterError(i ? key_of(i) : e.key(), what);
  }
  if (extras) *extras = x;
  return p;
}

void params_to_flat(const CasmfParams& p, const Extras& x, double* v) {
  const double f[kNProps] = {p.lambda0,
                             p.kappa,
                             p.kappa_s,
                             p.Ki,
                             p.nu,
                             p.M,
                             p.kt,
                             p.r,
                             p.beta,
                             p.Pr,
                             p.rc,
                             p.nc,
                             p.R0,
                             p.subloading ? 1.0 : 0.0,
                             p.flow_rule == FlowRule::rowe ? 0.0 : 1.0,
                             p.subloading_form == SubloadingForm::apex ? 0.0 : 1.0,
                             p.p_min,
                             p.alpha_T,
                             p.sfcc.cc.Tf,
                             p.sfcc.cc.Lf,
                             p.sfcc.cc.rho_i,
                             double(int(p.sfcc.type)),
                             p.sfcc.ga,
                             p.sfcc.gn,
                             p.sfcc.gc,
                             p.sfcc.Simax,
                             p.sfcc.Sr_fixed,
                             p.sfcc.W,
                             p.sfcc.Tm,
                             p.sfcc.Sres,
                             double(x.temperature_unit),
                             x.p0,
                             x.s0,
                             x.e0};
  for (int i = 0; i < kNProps; ++i) v[i] = f[i];
}

void state_to_flat(const MaterialState& s, double* v) {
  state_to_array(s, v);
}

MaterialState state_from_flat(const double* v) {
  auto key = [&](int i) { return "state[" + std::to_string(i) + "] " + kStateArrayNames[i]; };
  for (int i = 0; i < kNState; ++i)
    if (!std::isfinite(v[i])) throw ParameterError(key(i), "expected a finite number");
  if (!(v[6] > 0.0)) throw ParameterError(key(6), "expected p0* > 0 (Pa), got " + num(v[6]));
  if (!(v[7] >= 0.0)) throw ParameterError(key(7), "expected s0 >= 0 (Pa), got " + num(v[7]));
  if (!(v[8] > 0.0 && v[8] <= 1.0))
    throw ParameterError(key(8), "expected R in (0, 1], got " + num(v[8]));
  if (!(v[9] > 0.0)) throw ParameterError(key(9), "expected a void ratio e > 0, got " + num(v[9]));
  return state_from_array(v);
}

}  // namespace casmf::flat
