// The "mechanical" object of a scene (docs/sph-scenes.md, "Mechanics"), validated key by key.
#include <filesystem>

#include "casmf/io/input_error.hpp"
#include "casmf/io/material.hpp"
#include "scene_io/readers.hpp"

namespace casmf::sph {

namespace {

using json = nlohmann::json;

std::array<double, 2> pair_of(const JsonReader& r, const std::string& k, const std::string& what,
                              std::array<double, 2> fallback) {
  if (!r.has(k)) return fallback;
  const json& v = r.json().at(k);
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    r.fail(k, "expected 2 numbers: " + what + ", got " + v.dump());
  return {v[0].get<double>(), v[1].get<double>()};
}

int index_of(const JsonReader& r, const std::string& k, const std::string& what,
             const std::vector<std::string>& names) {
  if (!r.has(k)) r.fail(k, "missing: expected " + what);
  const std::string n = r.string(k, what);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == n) return int(i);
  std::string known;
  for (const auto& a : names) known += (known.empty() ? "" : ", ") + a;
  r.fail(k, "unknown " + what + " \"" + n + "\" (known: " + known + ")");
}

Side side_of(const JsonReader& r) {
  if (!r.has("side")) r.fail("side", "missing: expected x_min, x_max, y_min or y_max");
  const std::string s = r.string("side", "x_min, x_max, y_min or y_max");
  if (s == "x_min") return Side::x_min;
  if (s == "x_max") return Side::x_max;
  if (s == "y_min") return Side::y_min;
  if (s == "y_max") return Side::y_max;
  r.fail("side", "expected x_min, x_max, y_min or y_max, got \"" + s + "\"");
}

// The law thaw-elastic (docs/thaw-mechanism.md section 13.1); the freezing curve it needs is
// checked by read_mechanical_scene, which sees the heat materials.
void read_thaw_elastic(const JsonReader& r, MechMaterialSpec& m) {
  for (const char* k : {"file", "Sr", "plastic", "E_Pa", "nu", "alpha_T_1_K"})
    if (r.has(k)) r.fail(k, "not allowed with model \"thaw-elastic\"");
  m.type = MechMaterialSpec::Type::thaw_elastic;
  if (!r.has("E_frozen_Pa"))
    r.fail("E_frozen_Pa", "missing: expected Young's modulus of the frozen skeleton (Pa)");
  m.E_frozen = r.positive("E_frozen_Pa", "Young's modulus of the frozen skeleton (Pa)");
  m.nu_frozen = r.number("nu_frozen", "Poisson's ratio of the frozen skeleton (-)", 0.3);
  if (!(m.nu_frozen > -1.0 && m.nu_frozen < 0.5))
    r.fail("nu_frozen", "expected -1 < nu_frozen < 0.5 (-)");
  if (!r.has("mv_thawed_1_Pa"))
    r.fail("mv_thawed_1_Pa", "missing: expected the thawed soil's compressibility mv (1/Pa)");
  m.mv_thawed = r.positive("mv_thawed_1_Pa", "the thawed soil's compressibility mv (1/Pa)");
  m.nu_thawed = r.number("nu_thawed", "Poisson's ratio of the thawed skeleton (-)", 0.3);
  if (!(m.nu_thawed >= 0.0 && m.nu_thawed < 0.5))
    r.fail("nu_thawed", "expected 0 <= nu_thawed < 0.5 (-)");
  m.sigma0_thaw = r.number("sigma0_thaw_Pa", "the residual effective stress at thaw (Pa)", 0.0);
  if (!(m.sigma0_thaw >= 0.0)) r.fail("sigma0_thaw_Pa", "expected >= 0 (Pa)");
  if (r.has("M")) {
    m.M_thawed = r.number("M", "the critical-state ratio of the thawed cone (-)");
    if (!(m.M_thawed > 0.0)) r.fail("M", "expected M > 0 (-)");
  }
}

MechMaterialSpec read_mech_material(const JsonReader& r, const std::string& dir) {
  r.only({"model", "file", "Sr", "E_Pa", "nu", "rho_kg_m3", "alpha_T_1_K", "plastic", "E_frozen_Pa",
          "nu_frozen", "mv_thawed_1_Pa", "nu_thawed", "sigma0_thaw_Pa", "M"});
  MechMaterialSpec m;
  const std::string model =
      r.string("model", "\"casm-f\", \"elastic\" or \"thaw-elastic\"", "casm-f");
  m.rho = r.number("rho_kg_m3", "the density (kg/m^3)", 2000.0);
  if (!(m.rho > 0.0)) r.fail("rho_kg_m3", "expected a density > 0 (kg/m^3)");
  if (model == "thaw-elastic") {
    read_thaw_elastic(r, m);
    return m;
  }
  for (const char* k :
       {"E_frozen_Pa", "nu_frozen", "mv_thawed_1_Pa", "nu_thawed", "sigma0_thaw_Pa", "M"})
    if (r.has(k)) r.fail(k, "allowed only with model \"thaw-elastic\"");
  if (model == "elastic") {
    for (const char* k : {"file", "Sr", "plastic"})
      if (r.has(k)) r.fail(k, "not allowed with model \"elastic\"");
    if (!r.has("E_Pa")) r.fail("E_Pa", "missing: expected Young's modulus (Pa)");
    m.type = MechMaterialSpec::Type::elastic;
    m.E = r.positive("E_Pa", "Young's modulus (Pa)");
    if (!r.has("nu")) r.fail("nu", "missing: expected Poisson's ratio (-)");
    m.nu = r.number("nu", "Poisson's ratio (-)");
    if (!(m.nu > -1.0 && m.nu < 0.5)) r.fail("nu", "expected -1 < nu < 0.5 (-)");
    m.alpha_T = r.number("alpha_T_1_K", "the volumetric thermal expansion (1/K)", 0.0);
    if (!(m.alpha_T >= 0.0)) r.fail("alpha_T_1_K", "expected >= 0 (1/K)");
    return m;
  }
  if (model != "casm-f")
    r.fail("model", "expected \"casm-f\", \"elastic\" or \"thaw-elastic\", got \"" + model + "\"");
  for (const char* k : {"E_Pa", "nu", "alpha_T_1_K"})
    if (r.has(k)) r.fail(k, "not allowed with model \"casm-f\" (the material file gives it)");
  if (!r.has("file")) r.fail("file", "missing: expected a casm-f material file");
  std::filesystem::path p = r.string("file", "a material file");
  if (p.is_relative()) p = std::filesystem::path(dir) / p;
  if (!std::filesystem::exists(p)) r.fail("file", "no such material file: " + p.string());
  json mj = read_json_file(p.string());
  if (r.has("Sr")) {
    const double Sr = r.number("Sr", "the liquid saturation of the fixed freezing curve (-)");
    if (!(Sr > 0.0 && Sr <= 1.0)) r.fail("Sr", "expected 0 < Sr <= 1 (-)");
    mj.merge_patch(json{{"sfcc", {{"type", "fixed"}, {"Sr", Sr}}}});
  }
  const Material mat = material_from_json(mj, p.string());
  m.type = MechMaterialSpec::Type::casmf;
  m.file = p.string();
  m.model = std::make_shared<const CasmfModel>(mat.params);
  m.p0 = mat.initial.p0.value_or(NAN);
  m.s0 = mat.initial.s0.value_or(NAN);
  m.e0 = mat.initial.e0.value_or(NAN);
  m.OCR = mat.initial.OCR.value_or(NAN);
  m.plastic = r.boolean("plastic", true);
  return m;
}

}  // namespace

void mechanical_materials(const JsonReader& scene, Scene& s, std::map<std::string, int>& index) {
  if (!scene.has("mechanical"))
    scene.fail("mechanical", "missing: a mechanical scene needs the \"mechanical\" object");
  const JsonReader mech = scene.object("mechanical");
  if (!mech.has("materials")) mech.fail("materials", "missing: expected the materials object");
  const JsonReader mats = mech.object("materials");
  if (mats.json().empty()) mech.fail("materials", "expected at least one material");
  for (const auto& [name, v] : mats.json().items()) {
    (void)v;
    index[name] = int(s.materials.size());
    HeatMaterial h;  // placeholder: no heat is solved
    h.name = name;
    h.rho_c = 1.0;
    s.materials.push_back(h);
  }
}

namespace {

// The mechanical material of every scene material, by the scene's material index.
void read_mech_materials(const JsonReader& r, const Scene& s,
                         const std::map<std::string, int>& index,
                         const std::vector<std::string>& mat_names, MechanicalSpec& spec) {
  // materials, by the scene's material index
  if (!r.has("materials")) r.fail("materials", "missing: expected the materials object");
  const JsonReader mats = r.object("materials");
  spec.materials.resize(mat_names.size());
  std::vector<bool> seen(mat_names.size(), false);
  for (const auto& [name, v] : mats.json().items()) {
    (void)v;
    const auto it = index.find(name);
    if (it == index.end()) mats.fail(name, "not a material of the scene");
    spec.materials[it->second] = read_mech_material(mats.object(name), s.dir);
    seen[it->second] = true;
    if (spec.materials[it->second].type == MechMaterialSpec::Type::thaw_elastic) {
      if (!s.materials[it->second].has_curve)
        mats.object(name).fail(
            "model", "\"thaw-elastic\" needs a freezing curve (sfcc) in materials." + name);
      if (!s.hydraulic)
        mats.object(name).fail("model",
                               "\"thaw-elastic\" needs the pore water (\"hydraulic\" in physics): "
                               "the water takes the overburden at thaw");
    }
  }
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (!seen[i]) mats.fail(mat_names[i], "missing: every scene material needs a mechanical one");
}

// The initial state per body (absent: stress free).
void read_mech_initial(const JsonReader& r, const Scene& s,
                       const std::vector<std::string>& body_names, MechanicalSpec& spec) {
  // initial state per body (absent: stress free)
  spec.initial.resize(s.bodies.size());
  if (r.has("initial")) {
    const JsonReader in = r.object("initial");
    for (const auto& [name, v] : in.json().items()) {
      (void)v;
      int b = -1;
      for (std::size_t i = 0; i < body_names.size(); ++i)
        if (body_names[i] == name) b = int(i);
      if (b < 0) in.fail(name, "not a body of the scene");
      const JsonReader e = in.object(name);
      e.only({"p_star_Pa", "si_Pa", "p0_Pa", "s0_Pa", "e0", "velocity_m_s"});
      MechInitialSpec& I = spec.initial[b];
      I.p_star = e.number("p_star_Pa", "the isotropic confinement p* (Pa, compression +)", 0.0);
      I.si = e.number("si_Pa", "the suction (Pa)", 0.0);
      if (!(I.si >= 0.0)) e.fail("si_Pa", "expected a suction >= 0 (Pa)");
      I.p0 = e.number("p0_Pa", "the pre-consolidation pressure p0* (Pa)", NAN);
      I.s0 = e.number("s0_Pa", "the SI threshold s0 (Pa)", NAN);
      I.e0 = e.number("e0", "the void ratio (-)", NAN);
      I.v = pair_of(e, "velocity_m_s", "the initial velocity [vx, vy] (m/s)", {0.0, 0.0});
      const auto& mm = spec.materials[s.bodies[b].material];
      if (mm.type == MechMaterialSpec::Type::casmf && !(I.p_star > 0.0))
        e.fail("p_star_Pa", "a casm-f body needs a confinement p* > 0 (Pa)");
    }
  }
  for (std::size_t b = 0; b < s.bodies.size(); ++b)
    if (spec.materials[s.bodies[b].material].type == MechMaterialSpec::Type::casmf &&
        !(spec.initial[b].p_star > 0.0))
      r.fail("initial", "body \"" + body_names[b] + "\" is casm-f: give its p_star_Pa (> 0)");
}

// The artificial viscosity and the artificial stress.
void read_artificial_terms(const JsonReader& r, MechanicalSpec& spec) {
  if (r.has("artificial_viscosity")) {
    const JsonReader a = r.object("artificial_viscosity");
    a.only({"alpha", "beta"});
    spec.alpha_visc = a.number("alpha", "Monaghan's alpha (-)", 0.1);
    spec.beta_visc = a.number("beta", "Monaghan's beta (-)", 0.0);
    if (!(spec.alpha_visc >= 0.0)) a.fail("alpha", "expected >= 0 (-)");
    if (!(spec.beta_visc >= 0.0)) a.fail("beta", "expected >= 0 (-)");
  }
  if (r.has("artificial_stress")) {
    const JsonReader a = r.object("artificial_stress");
    a.only({"epsilon", "n"});
    spec.eps_stress = a.number("epsilon", "the artificial-stress factor (-)", 0.5);
    spec.n_stress = a.number("n", "the exponent n (-; default W(0)/W(dx))", 0.0);
    if (!(spec.eps_stress >= 0.0)) a.fail("epsilon", "expected >= 0 (-)");
    if (a.has("n") && !(spec.n_stress > 0.0)) a.fail("n", "expected > 0 (-)");
  }
}

void read_damping(const JsonReader& r, const std::map<std::string, int>& index,
                  const std::vector<std::string>& mat_names, MechanicalSpec& spec) {
  if (r.has("damping")) {
    const JsonReader d = r.object("damping");
    d.only({"eta", "materials"});
    spec.eta_damping = d.number("eta", "the damping factor eta_d (-)", 0.0);
    if (!(spec.eta_damping >= 0.0 && spec.eta_damping <= 1.0))
      d.fail("eta", "expected 0 <= eta_d <= 1 (-)");
    if (d.has("materials")) {
      const json& ml = d.json().at("materials");
      if (!ml.is_array() || ml.empty())
        d.fail("materials", "expected a non-empty list of material names (the damped ones)");
      spec.damped_materials.assign(mat_names.size(), 0);
      for (const json& e : ml) {
        if (!e.is_string()) d.fail("materials", "expected material names, got " + e.dump());
        const auto it = index.find(e.get<std::string>());
        if (it == index.end())
          d.fail("materials", "unknown material \"" + e.get<std::string>() + "\"");
        spec.damped_materials[it->second] = 1;
      }
    }
  }
}

// The gravity-loading stage and its p0 reset.
void read_gravity_loading(const JsonReader& r, MechanicalSpec& spec) {
  if (r.has("gravity_loading")) {
    const JsonReader g = r.object("gravity_loading");
    g.only({"eta", "ke_tolerance", "max_steps", "elastic", "p0_reset"});
    spec.gravity_loading = true;
    spec.loading_eta = g.number("eta", "the damping factor of the stage (-)", 0.1);
    if (!(spec.loading_eta > 0.0 && spec.loading_eta <= 1.0))
      g.fail("eta", "expected 0 < eta_d <= 1 (-)");
    spec.loading_ke_tolerance =
        g.number("ke_tolerance", "the kinetic energy over its largest value (-)", 1e-6);
    if (!(spec.loading_ke_tolerance > 0.0 && spec.loading_ke_tolerance < 1.0))
      g.fail("ke_tolerance", "expected 0 < tolerance < 1 (-)");
    spec.loading_max_steps = g.integer("max_steps", "the largest number of steps", 1000000);
    if (spec.loading_max_steps < 1) g.fail("max_steps", "expected >= 1");
    spec.loading_elastic = g.boolean("elastic", false);
    if (g.has("p0_reset")) {
      const JsonReader p = g.object("p0_reset");
      p.only({"OCR", "p0_min_Pa"});
      spec.loading_p0_reset = true;
      if (!p.has("OCR")) p.fail("OCR", "missing: expected the ratio p0*/p* after the stage (-)");
      spec.loading_OCR = p.number("OCR", "the ratio p0*/p* after the stage (-)");
      if (!(spec.loading_OCR >= 1.0)) p.fail("OCR", "expected OCR >= 1 (-)");
      spec.loading_p0_min = p.number("p0_min_Pa", "the floor of p* in the reset (Pa)", 0.0);
      if (!(spec.loading_p0_min >= 0.0)) p.fail("p0_min_Pa", "expected p0_min >= 0 (Pa)");
    }
  }
}

void read_walls(const JsonReader& r, const std::vector<std::string>& body_names,
                MechanicalSpec& spec) {
  if (r.has("walls")) {
    const json& arr = r.json().at("walls");
    if (!arr.is_array()) r.fail("walls", "expected a list of walls");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const JsonReader w(arr[i], r.file(), r.key("walls[" + std::to_string(i) + "]"));
      w.only({"body", "side", "type", "layers"});
      WallSpec ws;
      ws.body = index_of(w, "body", "body", body_names);
      ws.side = side_of(w);
      const std::string t = w.string("type", "\"no_slip\" or \"free_slip\"", "no_slip");
      if (t == "free_slip")
        ws.type = WallSpec::Type::free_slip;
      else if (t != "no_slip")
        w.fail("type", "expected \"no_slip\" or \"free_slip\", got \"" + t + "\"");
      ws.layers = w.integer("layers", "the number of dummy layers", 3);
      if (ws.layers < 2 || ws.layers > 6) w.fail("layers", "expected 2 to 6 layers");
      spec.walls.push_back(ws);
    }
  }
}

void read_driven(const JsonReader& r, const Scene& s, const std::vector<std::string>& body_names,
                 MechanicalSpec& spec) {
  if (r.has("driven")) {
    const json& arr = r.json().at("driven");
    if (!arr.is_array()) r.fail("driven", "expected a list of driven boundaries");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const JsonReader d(arr[i], r.file(), r.key("driven[" + std::to_string(i) + "]"));
      d.only({"body", "layers", "velocity_m_s", "origin_m", "gradient_1_s", "initialise_body",
              "whole_body"});
      DrivenSpec ds;
      ds.body = index_of(d, "body", "body", body_names);
      if (s.bodies[ds.body].polygon) d.fail("body", "a driven boundary needs a rectangular body");
      ds.layers = d.integer("layers", "the number of driven layers", 3);
      if (ds.layers < 2 || ds.layers > 6) d.fail("layers", "expected 2 to 6 layers");
      ds.v0 = pair_of(d, "velocity_m_s", "the velocity at the origin [vx, vy] (m/s)", {0, 0});
      const auto& bx = s.bodies[ds.body].box;
      ds.origin = pair_of(d, "origin_m", "the origin of the field [x, y] (m)",
                          {0.5 * (bx[0] + bx[2]), 0.5 * (bx[1] + bx[3])});
      if (!d.has("gradient_1_s"))
        d.fail("gradient_1_s", "missing: expected [dvx/dx, dvx/dy, dvy/dx, dvy/dy] (1/s)");
      const json& g = d.json().at("gradient_1_s");
      if (!g.is_array() || g.size() != 4)
        d.fail("gradient_1_s",
               "expected 4 numbers [dvx/dx, dvx/dy, dvy/dx, dvy/dy] (1/s), got " + g.dump());
      for (int k = 0; k < 4; ++k) {
        if (!g[k].is_number()) d.fail("gradient_1_s", "expected 4 numbers (1/s), got " + g.dump());
        ds.G[k] = g[k].get<double>();
      }
      ds.initialise_body = d.boolean("initialise_body", true);
      ds.whole_body = d.boolean("whole_body", false);
      spec.driven.push_back(ds);
    }
  }
}

void read_surcharge(const JsonReader& r, const Scene& s, const std::vector<std::string>& body_names,
                    MechanicalSpec& spec) {
  if (r.has("surcharge")) {
    const JsonReader q = r.object("surcharge");
    q.only({"body", "pressure_Pa"});
    spec.surcharge_body = index_of(q, "body", "body", body_names);
    if (s.bodies[spec.surcharge_body].polygon)
      q.fail("body", "a surcharge needs a rectangular body");
    if (!q.has("pressure_Pa"))
      q.fail("pressure_Pa", "missing: expected the surcharge on the top (Pa, compression +)");
    spec.surcharge = q.number("pressure_Pa", "the surcharge on the top (Pa, compression +)");
  }
}

}  // namespace

std::shared_ptr<const MechanicalSpec> read_mechanical_scene(
    const JsonReader& scene, const Scene& s, const std::map<std::string, int>& index) {
  const JsonReader r = scene.object("mechanical");
  r.only({"materials", "initial", "gravity_m_s2", "artificial_viscosity", "artificial_stress",
          "damping", "gravity_loading", "cfl", "jaumann", "neighbour_skin_over_dx", "walls",
          "driven", "surcharge"});
  auto spec = std::make_shared<MechanicalSpec>();
  std::vector<std::string> mat_names(index.size()), body_names;
  for (const auto& [n, i] : index) mat_names[i] = n;
  for (const BodySpec& b : s.bodies) body_names.push_back(b.name);

  read_mech_materials(r, s, index, mat_names, *spec);
  read_mech_initial(r, s, body_names, *spec);
  spec->gravity = pair_of(r, "gravity_m_s2", "the gravity [gx, gy] (m/s^2)", {0.0, 0.0});
  read_artificial_terms(r, *spec);
  read_damping(r, index, mat_names, *spec);
  read_gravity_loading(r, *spec);
  spec->cfl = r.number("cfl", "the solid Courant number (-)", 0.1);
  if (!(spec->cfl > 0.0 && spec->cfl <= 1.0)) r.fail("cfl", "expected 0 < cfl <= 1 (-)");
  spec->jaumann = r.boolean("jaumann", true);
  spec->skin_over_dx = r.number("neighbour_skin_over_dx", "the neighbour skin over dx (-)", 0.3);
  if (!(spec->skin_over_dx <= 1.0)) r.fail("neighbour_skin_over_dx", "expected <= 1 (-)");

  read_walls(r, body_names, *spec);
  read_driven(r, s, body_names, *spec);
  read_surcharge(r, s, body_names, *spec);
  return spec;
}

}  // namespace casmf::sph
