#include "casmf/io/material.hpp"

#include "casmf/io/input_error.hpp"
#include "casmf/io/json_reader.hpp"

namespace casmf {

FreezingCurve freezing_curve_from_json(const JsonReader& r, const ClausiusClapeyron& cc) {
  FreezingCurve c;
  c.cc = cc;
  const std::string type = r.string("type", "a freezing-curve type");
  if (!FreezingCurve::parse(type, c.type))
    r.fail("type", "expected van_genuchten, fixed, exponential or linear, got \"" + type + "\"");
  switch (c.type) {
    case SfccType::van_genuchten:
      r.only({"type", "ga", "gn", "gc", "Simax"});
      c.ga = r.number("ga", "the van Genuchten parameter ga (1/Pa)");
      c.gn = r.number("gn", "the van Genuchten exponent gn (-)");
      c.gc = r.number("gc", "the exponent gc (-)");
      c.Simax = r.number("Simax", "the maximum ice saturation (-)", 1.0);
      break;
    case SfccType::fixed:
      r.only({"type", "Sr"});
      c.Sr_fixed = r.number("Sr", "the prescribed liquid saturation (-)");
      break;
    case SfccType::exponential:
      r.only({"type", "Tf_C", "W", "Sres"});
      if (r.has("Tf_C")) c.cc.Tf = kZeroCelsius + r.number("Tf_C", "a freezing point (degC)");
      c.W = r.number("W", "the freezing band width (K)");
      c.Sres = r.number("Sres", "the residual liquid saturation (-)", 0.0);
      break;
    case SfccType::linear:
      r.only({"type", "Tf_C", "Tm_C", "Sres"});
      if (r.has("Tf_C")) c.cc.Tf = kZeroCelsius + r.number("Tf_C", "a freezing point (degC)");
      c.Tm = kZeroCelsius + r.number("Tm_C", "the end-of-freezing temperature (degC)");
      c.Sres = r.number("Sres", "the residual liquid saturation (-)", 0.0);
      break;
  }
  return c;
}

ThermalProperties thermal_from_json(const JsonReader& t, double rho_i) {
  t.only({"lambda_s", "lambda_l", "lambda_i", "c_s", "c_l", "c_i", "rho_s", "rho_l", "mixing"});
  ThermalProperties th;
  th.lambda_s = t.positive("lambda_s", "the solid conductivity (W/m/K)");
  th.lambda_l = t.positive("lambda_l", "the water conductivity (W/m/K)");
  th.lambda_i = t.positive("lambda_i", "the ice conductivity (W/m/K)");
  th.c_s = t.positive("c_s", "the solid heat capacity (J/kg/K)");
  th.c_l = t.positive("c_l", "the water heat capacity (J/kg/K)");
  th.c_i = t.positive("c_i", "the ice heat capacity (J/kg/K)");
  th.rho_s = t.positive("rho_s", "the solid density (kg/m^3)");
  th.rho_l = t.positive("rho_l", "the water density (kg/m^3)");
  th.rho_i = rho_i;
  th.mixing = t.choice("mixing", {"geometric", "arithmetic"}, "geometric") == 0
                  ? ConductivityMixing::geometric
                  : ConductivityMixing::arithmetic;
  return th;
}

namespace {

// The `hydraulic` object: the permeability law and the water storage n/Kl.
void hydraulic_from_json(const JsonReader& h, const CasmfParams& P, Material& m) {
  h.only({"k0", "e0_k", "Ck", "gl", "Srmin", "Srmax", "n_over_Kl", "m"});
  Permeability k;
  k.k0 = h.positive("k0", "the saturated hydraulic conductivity (m/s)");
  k.e0_k = h.positive("e0_k", "the reference void ratio of k0 (-)");
  k.Ck = h.positive("Ck", "the void-ratio coefficient Ck (-)");
  k.gl = h.number("gl", "the pore-connectivity exponent (-)", 0.5);
  k.Srmin = h.number("Srmin", "the residual saturation of Se (-)", 0.0);
  k.Srmax = h.number("Srmax", "the maximum saturation of Se (-)", 1.0);
  const double mdef = P.sfcc.type == SfccType::van_genuchten ? P.sfcc.gc : 0.5;
  k.m = h.number("m", "the relative-permeability exponent (-)", mdef);
  if (!(k.Srmax > k.Srmin)) h.fail("Srmax", "expected Srmax > Srmin (-)");
  if (!(k.m > 0.0 && k.m <= 1.0)) h.fail("m", "expected an exponent in (0, 1] (-)");
  m.n_over_Kl = h.number("n_over_Kl", "the water storage n/Kl (1/Pa)", 0.0);
  if (m.n_over_Kl < 0.0) h.fail("n_over_Kl", "expected a non-negative storage (1/Pa)");
  m.permeability = k;
}

// The `initial_state` object: defaults of p0, s0, e0 or OCR for the paths that use the material.
InitialStateDefaults initial_state_from_json(const JsonReader& s) {
  InitialStateDefaults d;
  s.only({"p0", "s0", "e0", "OCR"});
  if (s.has("p0")) d.p0 = s.positive("p0", "the initial p0* (Pa)");
  if (s.has("s0")) {
    d.s0 = s.number("s0", "the initial SI threshold s0 (Pa)");
    if (*d.s0 < 0.0) s.fail("s0", "expected s0 >= 0 (Pa)");
  }
  if (s.has("e0")) d.e0 = s.positive("e0", "the initial void ratio (-)");
  if (s.has("OCR")) {
    d.OCR = s.number("OCR", "the over-consolidation ratio p0*/p* (-)");
    if (*d.OCR < 1.0) s.fail("OCR", "expected OCR >= 1 (-)");
  }
  return d;
}

}  // namespace

Material material_from_json(const nlohmann::json& j, const std::string& file) {
  const JsonReader r(j, file);
  Material m;
  m.file = file;
  m.json = j;
  r.only({"model", "name",    "source",     "notes",        "lambda0",
          "kappa", "kappa_s", "Ki",         "nu",           "M",
          "kt",    "r",       "beta",       "Pr",           "rc",
          "nc",    "R0",      "subloading", "flow_rule",    "subloading_form",
          "p_min", "Tf_C",    "Lf",         "rho_i",        "alpha_T",
          "sfcc",  "thermal", "hydraulic",  "initial_state"});
  m.model = r.string("model", "the model name \"casm-f\"");
  if (m.model != "casm-f") r.fail("model", "expected \"casm-f\", got \"" + m.model + "\"");
  m.name = r.string("name", "a name", "");
  m.source = r.string("source", "a source", "");
  CasmfParams& P = m.params;
  P.lambda0 = r.number("lambda0", "the compression index (-)");
  P.kappa = r.number("kappa", "the swelling index (-)");
  P.kappa_s = r.number("kappa_s", "the SI swelling index (-)");
  P.Ki = r.number("Ki", "the ice bring-up stiffness (Pa)");
  P.nu = r.number("nu", "the Poisson ratio (-)");
  P.M = r.number("M", "the critical-state stress ratio (-)");
  P.kt = r.number("kt", "the cohesion parameter (-)");
  P.r = r.number("r", "the LC stiffness coefficient r (-)");
  P.beta = r.number("beta", "the LC stiffness coefficient beta (1/Pa)");
  P.Pr = r.number("Pr", "the reference pressure (Pa)");
  P.rc = r.number("rc", "the CASM spacing ratio (-)");
  P.nc = r.number("nc", "the CASM shape exponent (-)");
  P.R0 = r.number("R0", "the subloading evolution rate (-)");
  P.subloading = r.boolean("subloading");
  P.flow_rule =
      r.choice("flow_rule", {"rowe", "associated"}) == 0 ? FlowRule::rowe : FlowRule::associated;
  P.subloading_form = r.choice("subloading_form", {"apex", "literal"}, "apex") == 0
                          ? SubloadingForm::apex
                          : SubloadingForm::literal;
  P.p_min = r.number("p_min", "the elastic-stiffness floor (Pa)", 1e3);
  P.alpha_T = r.number("alpha_T", "the volumetric thermal expansion coefficient (1/K)");
  ClausiusClapeyron cc;
  cc.Tf = kZeroCelsius + r.number("Tf_C", "the freezing point (degC)");
  cc.Lf = r.number("Lf", "the latent heat of fusion (J/kg)");
  cc.rho_i = r.number("rho_i", "the ice density (kg/m^3)");
  P.sfcc = freezing_curve_from_json(r.object("sfcc"), cc);
  try {
    P.validate();
  } catch (const ParameterError& e) {
    const std::string& k = e.key();
    throw InputError(file, k, std::string(e.what()).substr(k.size() + 2));
  }
  if (r.has("thermal")) m.thermal = thermal_from_json(r.object("thermal"), cc.rho_i);

  if (r.has("hydraulic")) hydraulic_from_json(r.object("hydraulic"), P, m);
  if (r.has("initial_state")) m.initial = initial_state_from_json(r.object("initial_state"));
  return m;
}

Material load_material(const std::string& path) {
  return material_from_json(read_json_file(path), path);
}

nlohmann::json material_to_json(const Material& m) {
  nlohmann::json j = m.json;
  const CasmfParams& P = m.params;
  j["lambda0"] = P.lambda0;
  j["kappa"] = P.kappa;
  j["kappa_s"] = P.kappa_s;
  j["Ki"] = P.Ki;
  j["nu"] = P.nu;
  j["M"] = P.M;
  j["kt"] = P.kt;
  j["r"] = P.r;
  j["beta"] = P.beta;
  j["Pr"] = P.Pr;
  j["rc"] = P.rc;
  j["nc"] = P.nc;
  j["R0"] = P.R0;
  j["subloading"] = P.subloading;
  j["p_min"] = P.p_min;
  j["alpha_T"] = P.alpha_T;
  nlohmann::json init = nlohmann::json::object();
  if (m.initial.p0) init["p0"] = *m.initial.p0;
  if (m.initial.s0) init["s0"] = *m.initial.s0;
  if (m.initial.e0) init["e0"] = *m.initial.e0;
  if (m.initial.OCR) init["OCR"] = *m.initial.OCR;
  if (!init.empty()) j["initial_state"] = init;
  return j;
}

}  // namespace casmf
