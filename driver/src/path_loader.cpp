// Path files: parsing and validation. Every key is checked; messages name the file, the stage
// (stages[i], 0-based as in the file) and the key.
#include <cmath>
#include <filesystem>

#include "casmf/driver/path.hpp"
#include "casmf/io/json_reader.hpp"

namespace casmf::driver {

namespace {

namespace fs = std::filesystem;

const char* kComp[6] = {"xx", "yy", "zz", "xy", "yz", "zx"};

bool parse_type(const std::string& s, StageType& t) {
  static const std::map<std::string, StageType> m = {
      {"temperature", StageType::temperature},
      {"isotropic", StageType::isotropic},
      {"pq", StageType::pq},
      {"triaxial_drained", StageType::triaxial_drained},
      {"triaxial_undrained", StageType::triaxial_undrained},
      {"oedometric", StageType::oedometric},
      {"simple_shear", StageType::simple_shear},
      {"mixed", StageType::mixed}};
  auto it = m.find(s);
  if (it == m.end()) return false;
  t = it->second;
  return true;
}

Vec6 read_vec6(const JsonReader& r, const std::string& k, const std::string& what) {
  const auto& v = r.json().at(k);
  if (!v.is_array() || v.size() != 6)
    r.fail(k, "expected " + what + " as an array of 6 numbers [xx, yy, zz, xy, yz, zx]");
  Vec6 out;
  for (int i = 0; i < 6; ++i) {
    if (!v[i].is_number()) r.fail(k, "expected numbers, got " + v[i].dump());
    out[i] = v[i].get<double>();
  }
  return out;
}

Vec6 axisymmetric(double p, double q) {
  Vec6 s = Vec6::Zero();
  s[0] = s[1] = -(p - q / 3.0);
  s[2] = -(p + 2.0 * q / 3.0);
  return s;
}

Material read_material(const JsonReader& top, const std::string& file, PathSpec& spec) {
  nlohmann::json mj;
  std::string origin = file;
  if (!top.has("material")) top.fail("material", "missing (a material file path or an object)");
  const auto& m = top.json().at("material");
  if (m.is_string()) {
    fs::path p(m.get<std::string>());
    if (p.is_relative()) p = fs::path(file).parent_path() / p;
    origin = p.lexically_normal().string();
    if (!fs::exists(p)) top.fail("material", "material file '" + origin + "' not found");
    mj = read_json_file(origin);
    spec.inputs.push_back(origin);
  } else if (m.is_object()) {
    mj = m;
    origin = file + " (inline material)";
  } else {
    top.fail("material", "expected a file path (string) or an inline material object");
  }
  if (top.has("material_overrides")) {
    const auto& o = top.json().at("material_overrides");
    if (!o.is_object()) top.fail("material_overrides", "expected a JSON object");
    mj.merge_patch(o);
    origin += " with material_overrides of " + file;
  }
  try {
    return material_from_json(mj, origin);
  } catch (const InputError& e) {
    throw InputError(file, "material", std::string("material does not validate: ") + e.what());
  }
}

double read_substep_tolerance(const JsonReader& r, double dflt) {
  const double v = r.number("substep_tolerance", "a local error tolerance (-), 0 for off", dflt);
  if (!(v >= 0.0 && v < 1e-1)) r.fail("substep_tolerance", "expected 0 <= tol < 0.1");
  return v;
}

// The keys a stage of type t may hold.
std::set<std::string> stage_keys(StageType t) {
  std::set<std::string> allowed = {"type",       "name",      "increments",
                                   "to_C",       "to_si",     "stop_when",
                                   "on_failure", "tolerance", "substep_tolerance"};
  switch (t) {
    case StageType::temperature:
      break;
    case StageType::isotropic:
      allowed.insert("p");
      break;
    case StageType::pq:
      allowed.insert({"p", "q"});
      break;
    case StageType::triaxial_drained:
      allowed.insert({"axial_strain", "q"});
      break;
    case StageType::triaxial_undrained:
      allowed.insert("axial_strain");
      break;
    case StageType::oedometric:
      allowed.insert({"axial_strain", "axial_stress"});
      break;
    case StageType::simple_shear:
      allowed.insert("shear_strain");
      break;
    case StageType::mixed:
      allowed.insert("control");
      break;
  }
  return allowed;
}

// What every stage type reads: name, increments, the end temperature, tolerances, on_failure.
void read_stage_common(const JsonReader& r, const CasmfParams& P, double substep_tolerance,
                       const std::string& ts, Stage& st) {
  st.name = r.string("name", "a stage name", ts);
  if (!r.has("increments")) r.fail("increments", "missing (number of increments, >= 1)");
  st.increments = r.integer("increments", "the number of increments");
  if (st.increments < 1) r.fail("increments", "expected >= 1");
  if (r.has("to_C") && r.has("to_si")) r.fail("to_si", "give either to_C or to_si, not both");
  if (r.has("to_C")) {
    st.has_T = true;
    st.T_end = kZeroCelsius + r.number("to_C", "a temperature (degC)");
    if (st.T_end <= 0.0) r.fail("to_C", "below absolute zero");
  } else if (r.has("to_si")) {
    const double si = r.number("to_si", "a suction (Pa)");
    if (si < 0.0) r.fail("to_si", "expected a suction >= 0 (Pa)");
    st.has_T = true;
    st.T_end = P.sfcc.cc.temperature(si);
  }
  if (st.type == StageType::temperature && !st.has_T)
    r.fail("to_C", "a temperature stage needs to_C or to_si");
  st.tolerance = r.number("tolerance", "a relative tolerance (-)", 1e-10);
  if (!(st.tolerance > 0.0 && st.tolerance < 1e-2)) r.fail("tolerance", "expected 0 < tol < 1e-2");
  st.substep_tolerance = read_substep_tolerance(r, substep_tolerance);
  const std::string of = r.string("on_failure", "error or stop", "error");
  if (of != "error" && of != "stop") r.fail("on_failure", "expected \"error\" or \"stop\"");
  st.stop_on_failure = of == "stop";
}

// The six components of a mixed stage: {"s": net stress} or {"e": strain increment} each.
void read_mixed_control(const JsonReader& r, Stage& st) {
  if (!r.has("control")) r.fail("control", "missing: the mixed stage needs a control object");
  const JsonReader c = r.object("control");
  c.only({"xx", "yy", "zz", "xy", "yz", "zx"});
  for (int i = 0; i < 6; ++i) {
    if (!c.has(kComp[i]))
      c.fail(kComp[i], "missing: each of the six components needs {\"s\": Pa} or {\"e\": -}");
    const JsonReader ci = c.object(kComp[i]);
    ci.only({"s", "e"});
    if (ci.has("s") && ci.has("e")) ci.fail("s", "component is both stress- and strain-controlled");
    if (ci.has("s")) {
      st.control[i] = {Mode::stress, ci.number("s", "a net stress (Pa, tension +)")};
    } else if (ci.has("e")) {
      st.control[i] = {Mode::strain, ci.number("e", "a strain increment (-, tension +)")};
    } else {
      ci.fail("s", "missing: give \"s\" (net stress, Pa) or \"e\" (strain increment)");
    }
  }
}

// The targets of the stage's type.
void read_stage_targets(const JsonReader& r, const std::string& ts, Stage& st) {
  auto need = [&](const std::string& k, const std::string& what) {
    if (!r.has(k)) r.fail(k, "missing: the " + ts + " stage needs " + what);
    return r.number(k, what);
  };
  auto one_of = [&](const std::string& a, const std::string& b) {
    if (r.has(a) == r.has(b))
      r.fail(a, "the " + ts + " stage needs exactly one of " + a + ", " + b);
  };
  const char* p_what = "a net mean stress p (Pa, compression +)";
  const char* ea_what = "an axial strain increment (-, compression +)";
  switch (st.type) {
    case StageType::temperature:
      break;
    case StageType::isotropic:
      st.has_p = true;
      st.p = need("p", p_what);
      break;
    case StageType::pq:
      st.has_p = st.has_q = true;
      st.p = need("p", p_what);
      st.q = need("q", "a deviatoric stress q (Pa, axial compression +)");
      break;
    case StageType::triaxial_drained:
      one_of("axial_strain", "q");
      st.has_q = r.has("q");
      st.has_axial_strain = !st.has_q;
      if (st.has_q)
        st.q = r.number("q", "a deviatoric stress q (Pa)");
      else
        st.axial_strain = r.number("axial_strain", ea_what);
      break;
    case StageType::triaxial_undrained:
      st.has_axial_strain = true;
      st.axial_strain = need("axial_strain", ea_what);
      break;
    case StageType::oedometric:
      one_of("axial_strain", "axial_stress");
      st.has_axial_stress = r.has("axial_stress");
      st.has_axial_strain = !st.has_axial_stress;
      if (st.has_axial_stress)
        st.axial_stress = r.number("axial_stress", "an axial net stress (Pa, compression +)");
      else
        st.axial_strain = r.number("axial_strain", ea_what);
      break;
    case StageType::simple_shear:
      st.shear_strain = need("shear_strain", "an engineering shear strain gamma_zx (-)");
      break;
    case StageType::mixed:
      read_mixed_control(r, st);
      break;
  }
}

Stage read_stage(const JsonReader& r, const CasmfParams& P, double substep_tolerance) {
  Stage st;
  const std::string ts = r.string("type", "a stage type");
  if (!parse_type(ts, st.type))
    r.fail("type", "unknown stage type '" + ts +
                       "' (expected temperature, isotropic, pq, triaxial_drained, "
                       "triaxial_undrained, oedometric, simple_shear or mixed)");
  r.only(stage_keys(st.type));
  read_stage_common(r, P, substep_tolerance, ts, st);
  read_stage_targets(r, ts, st);
  if (r.has("stop_when")) {
    const JsonReader sw = r.object("stop_when");
    sw.only({"eq_stage", "ea_stage", "ev_stage", "q", "si_below", "si_above"});
    for (const auto& [k, v] : sw.json().items()) st.stop_when[k] = sw.number(k, "a bound");
  }
  return st;
}

// The initial temperature (temperature_C, si or the freezing point); returns the suction.
double read_initial_temperature(const JsonReader& in, const CasmfModel& model, PathSpec& spec) {
  const CasmfParams& P = spec.material.params;
  if (in.has("temperature_C") && in.has("si")) in.fail("si", "give temperature_C or si, not both");
  double si = 0.0;
  if (in.has("temperature_C")) {
    spec.T0 = kZeroCelsius + in.number("temperature_C", "a temperature (degC)");
    if (spec.T0 <= 0.0) in.fail("temperature_C", "below absolute zero");
    si = model.suction(spec.T0);
  } else if (in.has("si")) {
    si = in.number("si", "a suction (Pa)");
    if (si < 0.0) in.fail("si", "expected a suction >= 0 (Pa)");
    spec.T0 = P.sfcc.cc.temperature(si);
    si = model.suction(spec.T0);
  } else {
    spec.T0 = P.sfcc.cc.Tf;
  }
  return si;
}

// The initial solid-phase stress from one of p (+ q), stress (net) or p_star (+ q), stress_star.
void read_initial_stress(const JsonReader& in, const CasmfModel& model, double si, PathSpec& spec) {
  const double Sr = model.saturation(si);
  const int nnet = int(in.has("p")) + int(in.has("stress"));
  const int nstar = int(in.has("p_star")) + int(in.has("stress_star"));
  if (nnet + nstar != 1)
    in.fail("p", "give exactly one of p, stress (net) or p_star, stress_star (solid-phase)");
  if (in.has("q") && (in.has("stress") || in.has("stress_star")))
    in.fail("q", "q goes with p or p_star, not with a stress tensor");
  const double q = in.number("q", "a deviatoric stress (Pa)", 0.0);
  Vec6 sig_net;
  if (in.has("p")) {
    sig_net = axisymmetric(in.number("p", "a net mean stress (Pa, compression +)"), q);
    spec.sig_star0 = sig_net - Sr * si * identity6();
  } else if (in.has("stress")) {
    sig_net = read_vec6(in, "stress", "a net stress (Pa, tension +)");
    spec.sig_star0 = sig_net - Sr * si * identity6();
  } else if (in.has("p_star")) {
    spec.sig_star0 = axisymmetric(in.number("p_star", "a solid-phase mean stress (Pa)"), q);
  } else {
    spec.sig_star0 = read_vec6(in, "stress_star", "a solid-phase stress (Pa, tension +)");
  }
}

// p0 (or OCR), s0 and e0: given here or taken from the material's initial_state.
void read_initial_variables(const JsonReader& in, PathSpec& spec) {
  const double pstar = mean_pressure(spec.sig_star0);
  const InitialStateDefaults& D = spec.material.initial;
  if (in.has("p0")) {
    spec.p0 = in.positive("p0", "the unfrozen pre-consolidation pressure p0* (Pa)");
  } else if (in.has("OCR") || D.OCR) {
    const double ocr = in.has("OCR") ? in.number("OCR", "p0*/p* (-)") : *D.OCR;
    if (ocr < 1.0) in.fail("OCR", "expected OCR >= 1");
    spec.p0 = ocr * pstar;
    if (!(spec.p0 > 0.0)) in.fail("OCR", "OCR needs p* > 0");
  } else if (D.p0) {
    spec.p0 = *D.p0;
  } else {
    in.fail("p0", "missing here and in the material's initial_state");
  }
  if (in.has("s0"))
    spec.s0 = in.number("s0", "the SI threshold s0 (Pa)");
  else if (D.s0)
    spec.s0 = *D.s0;
  else
    in.fail("s0", "missing here and in the material's initial_state");
  if (in.has("e0"))
    spec.e0 = in.positive("e0", "the initial void ratio (-)");
  else if (D.e0)
    spec.e0 = *D.e0;
  else
    in.fail("e0", "missing here and in the material's initial_state");
}

// The `initial` object: temperature, stress and state variables, checked by building the state.
void read_initial(const JsonReader& top, const std::string& file, PathSpec& spec) {
  const CasmfModel model(spec.material.params);
  if (!top.has("initial")) top.fail("initial", "missing (the initial stress and suction)");
  const JsonReader in = top.object("initial");
  in.only({"p", "q", "stress", "p_star", "stress_star", "temperature_C", "si", "p0", "s0", "e0",
           "OCR"});
  const double si = read_initial_temperature(in, model, spec);
  read_initial_stress(in, model, si, spec);
  read_initial_variables(in, spec);
  try {
    (void)model.initial_state(spec.sig_star0, spec.p0, std::max(spec.s0, si), spec.e0, si);
  } catch (const ParameterError& e) {
    throw InputError(file, "initial", e.what());
  }
}

}  // namespace

PathSpec path_from_json(const nlohmann::json& j, const std::string& file) {
  PathSpec spec;
  spec.file = file;
  const JsonReader top(j, file);
  top.only({"material", "material_overrides", "initial", "stages", "name", "description",
            "substep_tolerance"});
  const double substep_tolerance = read_substep_tolerance(top, kDefaultSubstepTolerance);
  spec.material = read_material(top, file, spec);
  read_initial(top, file, spec);
  if (!top.has("stages")) top.fail("stages", "missing (an array of stages)");
  const auto& sj = j.at("stages");
  if (!sj.is_array() || sj.empty()) top.fail("stages", "expected a non-empty array of stages");
  for (size_t i = 0; i < sj.size(); ++i) {
    const std::string key = "stages[" + std::to_string(i) + "]";
    if (!sj[i].is_object()) throw InputError(file, key, "expected a stage object");
    spec.stages.push_back(
        read_stage(JsonReader(sj[i], file, key), spec.material.params, substep_tolerance));
  }
  return spec;
}

PathSpec load_path(const std::string& file) {
  if (!fs::exists(file)) throw InputError(file, "", "path file not found");
  const nlohmann::json j = read_json_file(file);
  PathSpec spec = path_from_json(j, file);
  spec.inputs.insert(spec.inputs.begin(), file);
  return spec;
}

}  // namespace casmf::driver
