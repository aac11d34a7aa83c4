// The scene file's reader, part one: the checked key readers, the physics, thermal options,
// materials and bodies, and scene_from_json, which reads the blocks in order
// (scene_parts.cpp: the rest; docs/sph-scenes.md is the schema).
#include "casmf/sph/scene_json.hpp"

#include <cmath>
#include <filesystem>
#include <map>

#include "casmf/io/input_error.hpp"
#include "casmf/io/material.hpp"
#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"
#include "scene_io/readers.hpp"
#include "scene_io/scene_reader.hpp"

namespace casmf::sph::scene_keys {

using nlohmann::json;

// Required keys: a missing one is reported with what was expected (JsonReader only says
// "missing").
void need(const JsonReader& r, const std::string& k, const std::string& what) {
  if (!r.has(k)) r.fail(k, "missing: expected " + what);
}
double req_number(const JsonReader& r, const std::string& k, const std::string& what) {
  need(r, k, what);
  return r.number(k, what);
}
double req_positive(const JsonReader& r, const std::string& k, const std::string& what) {
  need(r, k, what);
  return r.positive(k, what);
}
std::string req_string(const JsonReader& r, const std::string& k, const std::string& what) {
  need(r, k, what);
  return r.string(k, what);
}
JsonReader req_object(const JsonReader& r, const std::string& k, const std::string& what) {
  need(r, k, what);
  return r.object(k);
}

// Array access in the JsonReader style: the element readers carry "key[i]" in messages.
const json& array_at(const JsonReader& r, const std::string& k, const std::string& what) {
  if (!r.has(k)) r.fail(k, "missing: expected " + what);
  const json& v = r.json().at(k);
  if (!v.is_array()) r.fail(k, "expected " + what + " (an array), got " + v.dump());
  return v;
}

std::vector<double> numbers(const JsonReader& r, const std::string& k, const std::string& what,
                            std::size_t n) {
  const json& v = array_at(r, k, what);
  if (n && v.size() != n)
    r.fail(k, "expected " + std::to_string(n) + " numbers: " + what + ", got " + v.dump());
  std::vector<double> out;
  for (const auto& e : v) {
    if (!e.is_number()) r.fail(k, "expected numbers: " + what + ", got " + v.dump());
    out.push_back(e.get<double>());
  }
  return out;
}

std::array<double, 2> point(const JsonReader& r, const std::string& k, const std::string& what) {
  const auto v = numbers(r, k, what, 2);
  return {v[0], v[1]};
}

std::array<double, 4> box(const JsonReader& r, const std::string& k) {
  const auto v = numbers(r, k, "[x_min, y_min, x_max, y_max] (m)", 4);
  if (!(v[2] > v[0] && v[3] > v[1]))
    r.fail(k, "expected x_max > x_min and y_max > y_min (m), got " + r.json().at(k).dump());
  return {v[0], v[1], v[2], v[3]};
}

ThermalProperties read_thermal(const JsonReader& t, double rho_i) {
  return thermal_from_json(t, rho_i);  // the material files' reader
}

HeatMaterial read_material(const JsonReader& r, const std::string& name, const std::string& dir,
                           bool advection) {
  r.only({"file", "porosity", "thermal", "sfcc", "Tf_C", "Lf_J_kg", "rho_i_kg_m3", "rho_c_J_m3K",
          "lambda_W_mK", "rho_c_adv_J_m3K", "notes", "conductivity_factor"});
  HeatMaterial m;
  m.name = name;
  // a factor on every conductivity (the paper's acceleration of the thaw, section 5.5.1)
  const double fk = r.number("conductivity_factor", "the factor on the conductivities (-)", 1.0);
  if (!(fk > 0.0)) r.fail("conductivity_factor", "expected a factor > 0 (-)");
  if (r.has("rho_c_J_m3K")) {
    // constant model (verification problems)
    for (const char* k : {"file", "thermal", "sfcc"})
      if (r.has(k))
        r.fail(k, "not allowed with rho_c_J_m3K (a constant-capacity material has no mixture)");
    // a porosity only for the pore-water storage n Sr / Kl (no phase change here)
    m.porosity = r.number("porosity", "the porosity (-)", 0.0);
    if (!(m.porosity >= 0.0 && m.porosity < 1.0)) r.fail("porosity", "expected 0 <= n < 1 (-)");
    m.rho_c = req_positive(r, "rho_c_J_m3K", "the volumetric heat capacity (J/m^3/K)");
    if (!r.has("lambda_W_mK")) r.fail("lambda_W_mK", "missing: expected a conductivity (W/m/K)");
    if (r.json().at("lambda_W_mK").is_object()) {
      const JsonReader l = r.object("lambda_W_mK");
      l.only({"type", "a", "b"});
      const std::string t = req_string(l, "type", "\"constant\" or \"exp\"");
      m.law.a = req_positive(l, "a", "the conductivity factor a (W/m/K)");
      if (t == "exp") {
        m.law.type = ConductivityLaw::Type::exp;
        m.law.b = req_number(l, "b", "the exponent b of a exp(b T_C) (1/degC)");
      } else if (t != "constant") {
        l.fail("type", "expected \"constant\" or \"exp\", got \"" + t + "\"");
      }
    } else {
      m.law.a = req_positive(r, "lambda_W_mK", "the conductivity (W/m/K)");
    }
    if (advection || r.has("rho_c_adv_J_m3K"))
      m.rho_c_adv = req_positive(r, "rho_c_adv_J_m3K", "the (rho c) of the moving water (J/m^3/K)");
    m.law.a *= fk;
    return m;
  }
  m.mixture = true;
  if (r.has("lambda_W_mK")) r.fail("lambda_W_mK", "only allowed with rho_c_J_m3K");
  m.porosity = req_number(r, "porosity", "the porosity (-)");
  if (!(m.porosity > 0.0 && m.porosity < 1.0)) r.fail("porosity", "expected 0 < n < 1 (-)");
  if (r.has("file")) {
    for (const char* k : {"thermal", "sfcc", "Tf_C", "Lf_J_kg", "rho_i_kg_m3"})
      if (r.has(k)) r.fail(k, "not allowed with \"file\" (the material file gives it)");
    std::filesystem::path p = req_string(r, "file", "a material file path (relative to the scene)");
    if (p.is_relative()) p = std::filesystem::path(dir) / p;
    const Material mat = load_material(p.string());
    m.file = p.string();
    if (!mat.thermal)
      r.fail("file", "the material file " + p.string() + " has no \"thermal\" object");
    m.props = *mat.thermal;
    m.curve = mat.params.sfcc;
    m.has_curve = true;
  } else {
    ClausiusClapeyron cc;
    cc.Tf = kZeroCelsius + r.number("Tf_C", "the freezing point (degC)", 0.0);
    cc.Lf = r.number("Lf_J_kg", "the latent heat of fusion (J/kg)", cc.Lf);
    cc.rho_i = r.number("rho_i_kg_m3", "the ice density (kg/m^3)", cc.rho_i);
    m.props = read_thermal(req_object(r, "thermal", "a thermal object"), cc.rho_i);
    if (r.has("sfcc")) {
      m.curve = freezing_curve_from_json(r.object("sfcc"), cc);
      m.has_curve = true;
    } else {
      m.curve.cc = cc;
    }
  }
  m.props.lambda_s *= fk;
  m.props.lambda_l *= fk;
  m.props.lambda_i *= fk;
  m.rho_c_adv = r.number("rho_c_adv_J_m3K", "the (rho c) of the moving water (J/m^3/K)",
                         m.props.rho_l * m.props.c_l);
  if (!(m.rho_c_adv > 0.0)) r.fail("rho_c_adv_J_m3K", "expected > 0 (J/m^3/K)");
  return m;
}

Side read_side(const JsonReader& r) {
  const std::string s = req_string(r, "side", "x_min, x_max, y_min or y_max");
  if (s == "x_min") return Side::x_min;
  if (s == "x_max") return Side::x_max;
  if (s == "y_min") return Side::y_min;
  if (s == "y_max") return Side::y_max;
  r.fail("side", "expected x_min, x_max, y_min or y_max, got \"" + s + "\"");
}

bool sorted_increasing(const std::vector<double>& v) {
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1])) return false;
  return true;
}

}  // namespace casmf::sph::scene_keys

namespace casmf::sph {

using nlohmann::json;
using namespace scene_keys;

// "physics": which of thermal, hydraulic and mechanical, and how they join.
void SceneReader::physics() {
  {
    const json& p = array_at(r, "physics", "a list of physics, e.g. [\"thermal\"]");
    bool thermal = false;
    for (const auto& e : p) {
      const std::string v = e.is_string() ? e.get<std::string>() : e.dump();
      if (v == "thermal")
        thermal = true;
      else if (v == "hydraulic")
        hydraulic = true;
      else if (v == "mechanical")
        mechanical = true;
      else
        r.fail("physics", "expected \"thermal\", \"hydraulic\" or \"mechanical\", got " + e.dump());
    }
    // Joined: thermal, thermal + hydraulic (rigid), mechanical alone, and mechanical with
    // thermal and/or hydraulic (coupled). Hydraulic without thermal keeps T at its initial field.
    if (!thermal && !mechanical)
      r.fail("physics",
             "expected [\"thermal\"], [\"thermal\", \"hydraulic\"], [\"mechanical\"] or "
             "\"mechanical\" with \"thermal\" and/or \"hydraulic\"");
    if (hydraulic && !thermal && !mechanical)
      r.fail("physics", "\"hydraulic\" needs \"thermal\" (rigid) or \"mechanical\" (coupled)");
    s.thermal = thermal;
  }
}

// "thermal": the heat options (read before the materials: advection needs rho_c_adv).
void SceneReader::thermal() {
  const JsonReader t = req_object(r, "thermal", "a thermal object");
  t.only({"gradient", "first_order_correction", "max_condition", "advection", "stabilisation",
          "latent_heat", "free_surface", "dispersion_correction"});
  const std::string g = t.string("gradient", "\"corrected\" or \"symmetric\"", "corrected");
  if (g == "symmetric") {
    s.corrected = false;
    s.first_order_correction = false;
  } else if (g != "corrected") {
    t.fail("gradient", "expected \"corrected\" or \"symmetric\", got \"" + g + "\"");
  }
  s.first_order_correction = t.boolean("first_order_correction", s.first_order_correction);
  s.max_condition = t.number("max_condition", "the largest condition number of L (-)", 50.0);
  if (!(s.max_condition >= 1.0)) t.fail("max_condition", "expected >= 1 (-)");
  if (t.has("advection") && t.json().at("advection").is_string()) {
    // "darcy": the water's computed flux carries the heat; "none": no advection
    const std::string a = t.string("advection", "\"darcy\", \"none\" or an object");
    if (a == "darcy") {
      if (!hydraulic)
        t.fail("advection", "\"darcy\" needs \"hydraulic\" in physics (the computed flux)");
      s.advection = true;
      s.advection_flux = Scene::AdvectionFlux::darcy;
    } else if (a != "none") {
      t.fail("advection",
             "expected \"darcy\", \"none\" or an object with darcy_flux_m_s or "
             "seepage_velocity_m_s (the prescribed flux), got \"" +
                 a + "\"");
    }
  } else if (t.has("advection")) {
    const JsonReader a = t.object("advection");
    a.only({"darcy_flux_m_s", "seepage_velocity_m_s"});
    const bool df = a.has("darcy_flux_m_s"), sv = a.has("seepage_velocity_m_s");
    if (df == sv)
      a.fail("darcy_flux_m_s", "expected exactly one of darcy_flux_m_s and seepage_velocity_m_s");
    s.advection = true;
    s.advection_flux = Scene::AdvectionFlux::prescribed;
    s.seepage_velocity = sv;
    s.q = df ? point(a, "darcy_flux_m_s", "the Darcy flux [qx, qy] (m/s)")
             : point(a, "seepage_velocity_m_s", "the seepage velocity [wx, wy] (m/s)");
  }
  if (t.has("stabilisation")) {
    const JsonReader st = t.object("stabilisation");
    st.only({"enabled", "delta0"});
    s.stabilise = st.boolean("enabled");
    s.delta0 = st.number("delta0", "the diffusion coefficient delta0 (-)", 0.1);
    if (!(s.delta0 >= 0.0)) st.fail("delta0", "expected delta0 >= 0 (-)");
  }
  s.dispersion_correction = t.boolean("dispersion_correction", false);
  if (s.dispersion_correction && !s.advection)
    t.fail("dispersion_correction", "needs thermal.advection (it corrects the advective gradient)");
  const std::string lh = t.string("latent_heat", "\"apparent\" or \"enthalpy\"", "apparent");
  if (lh == "enthalpy")
    s.enthalpy_form = true;
  else if (lh != "apparent")
    t.fail("latent_heat", "expected \"apparent\" or \"enthalpy\", got \"" + lh + "\"");
  if (t.has("free_surface")) {
    const JsonReader f = t.object("free_surface");
    f.only({"T_C", "threshold", "h_W_m2K"});
    s.free_surface = true;
    s.free_surface_T_C = req_number(f, "T_C", "the free-surface temperature (degC)");
    s.free_surface_threshold =
        f.number("threshold", "the Shepard-sum threshold of the free surface (-)", 0.84);
    if (!(s.free_surface_threshold > 0.0 && s.free_surface_threshold < 1.0))
      f.fail("threshold", "expected 0 < threshold < 1 (-)");
    if (f.has("h_W_m2K"))
      s.free_surface_h_W_m2K =
          req_positive(f, "h_W_m2K", "the heat-transfer coefficient (W/m^2/K)");
  }
}

// "materials" (or mechanical.materials for a mechanical-only scene).
void SceneReader::materials() {
  if (!s.thermal && !hydraulic) {  // mechanical only: materials come from mechanical.materials
    if (r.has("materials"))
      r.fail("materials", "not used without \"thermal\": give mechanical.materials");
    if (r.has("boundaries"))
      r.fail("boundaries", "thermal boundaries need \"thermal\": give mechanical.walls");
    mechanical_materials(r, s, mat_index);
  } else {
    const JsonReader m = req_object(r, "materials", "the materials object");
    if (m.json().empty()) r.fail("materials", "expected at least one material");
    for (const auto& [name, v] : m.json().items()) {
      (void)v;
      mat_index[name] = int(s.materials.size());
      s.materials.push_back(read_material(m.object(name), name, s.dir, s.advection));
      // n Sr w needs a porosity: a constant-capacity material would silently carry no flux
      if (s.seepage_velocity && !s.materials.back().mixture)
        m.fail(name,
               "thermal.advection.seepage_velocity_m_s needs mixture materials (with a "
               "porosity); give darcy_flux_m_s (m/s) for constant-capacity materials");
    }
  }
}

int SceneReader::material_of(const JsonReader& b, const std::string& k) const {
  const std::string n = b.string(k, "a material name");
  const auto it = mat_index.find(n);
  if (it == mat_index.end()) {
    std::string known;
    for (const auto& [a, i] : mat_index) known += (known.empty() ? "" : ", ") + a;
    b.fail(k, "unknown material \"" + n + "\" (materials: " + known + ")");
  }
  return it->second;
}

// "bodies": rectangles or polygons, with their layers.
void SceneReader::bodies() {
  {
    const json& arr = array_at(r, "bodies", "a list of bodies");
    if (arr.empty()) r.fail("bodies", "expected at least one body");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const JsonReader b(arr[i], file, "bodies[" + std::to_string(i) + "]");
      b.only({"name", "rectangle_m", "polygon_m", "material", "layers"});
      BodySpec body;
      body.name = b.string("name", "a body name", "body" + std::to_string(i));
      if (body_index.count(body.name)) b.fail("name", "duplicate body name \"" + body.name + "\"");
      const bool rect = b.has("rectangle_m"), poly = b.has("polygon_m");
      if (rect == poly) b.fail("rectangle_m", "expected exactly one of rectangle_m and polygon_m");
      if (rect) {
        body.box = box(b, "rectangle_m");
      } else {
        body.polygon = true;
        const json& pv = array_at(b, "polygon_m", "a list of [x, y] vertices (m)");
        if (pv.size() < 3) b.fail("polygon_m", "expected at least 3 vertices [x, y] (m)");
        body.box = {INFINITY, INFINITY, -INFINITY, -INFINITY};
        for (const auto& e : pv) {
          if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number())
            b.fail("polygon_m", "expected vertices [x, y] (m), got " + e.dump());
          const std::array<double, 2> p{e[0].get<double>(), e[1].get<double>()};
          body.vertices.push_back(p);
          body.box = {std::min(body.box[0], p[0]), std::min(body.box[1], p[1]),
                      std::max(body.box[2], p[0]), std::max(body.box[3], p[1])};
        }
      }
      body.material = material_of(b, "material");
      if (b.has("layers")) {
        const json& la = array_at(b, "layers", "a list of layers");
        for (std::size_t k = 0; k < la.size(); ++k) {
          const JsonReader l(la[k], file, b.key("layers[" + std::to_string(k) + "]"));
          l.only({"y_min_m", "y_max_m", "material"});
          Layer L;
          L.y_min = req_number(l, "y_min_m", "the bottom of the layer (m)");
          L.y_max = req_number(l, "y_max_m", "the top of the layer (m)");
          if (!(L.y_max > L.y_min)) l.fail("y_max_m", "expected y_max_m > y_min_m (m)");
          L.material = material_of(l, "material");
          body.layers.push_back(L);
        }
      }
      body_index[body.name] = int(s.bodies.size());
      s.bodies.push_back(body);
    }
  }
}

namespace {

// "periodic": {"axis": "x", "length_m"}: every body spans [x0, x0 + L] in x, no boundary or
// wall on an x side (the period joins them), and the period holds three neighbour cells of the
// largest search radius (2h plus the solid's skin). docs/sph-scenes.md, "Periodic scenes".
void read_periodic(const JsonReader& r, Scene& s) {
  const JsonReader p = r.object("periodic");
  p.only({"axis", "length_m"});
  if (p.string("axis", "the periodic axis (\"x\")", "x") != "x")
    p.fail("axis", "expected \"x\" (only x can be periodic)");
  const double L = req_positive(p, "length_m", "the period along x (m)");
  const double x0 = s.bodies.front().box[0];
  for (const BodySpec& b : s.bodies)
    if (b.polygon || std::abs(b.box[0] - x0) > 1e-9 * L || std::abs(b.box[2] - x0 - L) > 1e-9 * L)
      p.fail("length_m", "expected every body to be a rectangle spanning [" + std::to_string(x0) +
                             ", x0 + length_m] in x (body \"" + b.name + "\" does not)");
  for (const BoundarySpec& bc : s.boundaries)
    if (bc.side == Side::x_min || bc.side == Side::x_max)
      r.fail("boundaries",
             "boundary \"" + bc.name +
                 "\" sits on an x side of a scene periodic in x (the period joins them)");
  double skin = 0.0;
  if (s.mechanical) {
    for (const WallSpec& w : s.mechanical->walls)
      if (w.side == Side::x_min || w.side == Side::x_max)
        r.object("mechanical").fail("walls", "a wall on an x side of a scene periodic in x");
    skin = std::max(0.0, s.mechanical->skin_over_dx) * s.dx;
  }
  const double radius = 2.0 * s.h_ratio * s.dx + skin;
  if (L < 3.0 * radius)
    p.fail("length_m", "expected a period of at least three search radii, " +
                           std::to_string(3.0 * radius) +
                           " m (2h + skin = " + std::to_string(radius) + " m)");
  s.periodic_L = L;
  s.periodic_x0 = x0;
}

// hydraulic.elevation_head "gravity": the elevation term -rho_l g . x along the mechanical
// gravity, whose magnitude must be the water's g (the flow law's gamma_w = rho_l g).
void head_along_gravity(const JsonReader& r, Scene& s) {
  HydraulicSpec& h = *s.hydraulic;
  const JsonReader hr = r.object("hydraulic");
  if (!s.mechanical)
    hr.fail("elevation_head", "\"gravity\" needs the mechanical physics and its gravity_m_s2");
  const auto& g = s.mechanical->gravity;
  const double gn = std::hypot(g[0], g[1]);
  if (!(gn > 0.0))
    hr.fail("elevation_head", "\"gravity\" needs a non-zero mechanical.gravity_m_s2 (m/s^2)");
  if (std::abs(gn - h.g) > 1e-9 * h.g)
    hr.fail("g_m_s2", "expected the magnitude of mechanical.gravity_m_s2, " + std::to_string(gn) +
                          " m/s^2, with elevation_head \"gravity\"");
  h.head_gradient = {-h.rho_l * g[0], -h.rho_l * g[1]};
}

// coupling.quasi_static.split "fixed_stress": its storage is the thaw-elastic law's mv, carried
// by the implicit water step.
void check_fixed_stress(const JsonReader& r, const Scene& s) {
  bool thaw = false;
  if (s.mechanical)
    for (const MechMaterialSpec& m : s.mechanical->materials)
      thaw = thaw || m.type == MechMaterialSpec::Type::thaw_elastic;
  if (!s.hydraulic || s.hydraulic->integrator != WaterIntegrator::implicit || !thaw)
    r.object("coupling")
        .object("quasi_static")
        .fail("split",
              "\"fixed_stress\" needs the implicit water (hydraulic.integrator "
              "\"implicit\") and a thaw-elastic material (its mv is the storage)");
}

}  // namespace

Scene scene_from_json(const json& j, const std::string& file, const SceneOverrides& ov) {
  const JsonReader r(j, file);
  r.only({"name", "description", "dimension", "dx_m", "h_over_dx", "physics", "materials", "bodies",
          "boundaries", "thermal", "hydraulic", "mechanical", "coupling", "initial", "time",
          "outputs", "reference", "periodic"});
  Scene s;
  s.file = file;
  s.dir = std::filesystem::path(file).parent_path().string();
  s.name = r.string("name", "a scene name", std::filesystem::path(file).stem().string());
  s.dimension = r.integer("dimension", "the dimension (2)", 2);
  if (s.dimension != 2) r.fail("dimension", "expected 2 (3D is not available yet)");
  s.dx = ov.dx ? *ov.dx : req_positive(r, "dx_m", "the particle spacing (m)");
  if (!(s.dx > 0.0)) r.fail("dx_m", "expected a particle spacing > 0 (m)");
  s.h_ratio = r.number("h_over_dx", "the smoothing-length ratio h/dx (-)", 1.2);
  if (!(s.h_ratio >= 1.0 && s.h_ratio <= 2.0)) r.fail("h_over_dx", "expected 1 <= h/dx <= 2 (-)");

  SceneReader sr{r, file, ov, s};
  sr.physics();
  if (r.has("thermal")) sr.thermal();
  sr.materials();
  sr.bodies();
  if (r.has("boundaries")) sr.boundaries();
  sr.initial();
  sr.time();
  if (sr.hydraulic)
    read_hydraulic(r, s);
  else if (r.has("hydraulic"))
    r.fail("hydraulic", "needs \"hydraulic\" in physics");
  if (r.has("outputs")) sr.outputs();
  if (r.has("reference")) sr.reference();
  sr.coupling();
  sr.integrator_checks();
  if (r.has("periodic")) read_periodic(r, s);
  if (s.hydraulic && s.hydraulic->head_along_gravity) head_along_gravity(r, s);
  if (s.coupling && s.coupling->quasi_static && s.coupling->quasi_static->fixed_stress)
    check_fixed_stress(r, s);
  if (!ov.vtu) s.vtu_interval_s = -1.0;
  return s;
}

// the names in the order of the enumerators
const char* name(HeatIntegrator i) {
  static const char* const names[] = {"explicit", "cvode", "implicit"};
  return names[int(i)];
}

const char* name(HeatScheme s) {
  static const char* const names[] = {"euler", "ssprk3"};
  return names[int(s)];
}

const char* name(WaterIntegrator i) {
  static const char* const names[] = {"explicit", "tpi", "implicit"};
  return names[int(i)];
}

Scene load_scene(const std::string& path, const SceneOverrides& o) {
  if (!std::filesystem::exists(path)) throw InputError(path, "", "no such scene file");
  const json j = read_json_file(path);
  return scene_from_json(j, path, o);
}

}  // namespace casmf::sph
