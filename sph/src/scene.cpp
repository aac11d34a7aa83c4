#include "casmf/sph/scene.hpp"

#include <cmath>
#include <filesystem>
#include <map>

#include "casmf/io/input_error.hpp"
#include "casmf/io/json_reader.hpp"
#include "casmf/io/material.hpp"
#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"

namespace casmf::sph {

namespace {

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
                            std::size_t n = 0) {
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

}  // namespace

Scene scene_from_json(const json& j, const std::string& file, const SceneOverrides& ov) {
  const JsonReader r(j, file);
  r.only({"name", "description", "dimension", "dx_m", "h_over_dx", "physics", "materials", "bodies",
          "boundaries", "thermal", "hydraulic", "mechanical", "coupling", "initial", "time",
          "outputs", "reference"});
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

  // physics
  bool hydraulic = false;
  bool mechanical = false;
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

  // thermal options (read before materials: advection needs rho_c_adv)
  if (r.has("thermal")) {
    const JsonReader t = req_object(r, "thermal", "a thermal object");
    t.only({"gradient", "first_order_correction", "max_condition", "advection", "stabilisation",
            "latent_heat", "free_surface"});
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
    if (t.has("advection")) {
      const JsonReader a = t.object("advection");
      a.only({"darcy_flux_m_s", "seepage_velocity_m_s"});
      const bool df = a.has("darcy_flux_m_s"), sv = a.has("seepage_velocity_m_s");
      if (df == sv)
        a.fail("darcy_flux_m_s", "expected exactly one of darcy_flux_m_s and seepage_velocity_m_s");
      s.advection = true;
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

  // materials
  std::map<std::string, int> mat_index;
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
  auto material_of = [&](const JsonReader& b, const std::string& k) {
    const std::string n = b.string(k, "a material name");
    const auto it = mat_index.find(n);
    if (it == mat_index.end()) {
      std::string known;
      for (const auto& [a, i] : mat_index) known += (known.empty() ? "" : ", ") + a;
      b.fail(k, "unknown material \"" + n + "\" (materials: " + known + ")");
    }
    return it->second;
  };

  // bodies
  std::map<std::string, int> body_index;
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

  // boundaries
  if (r.has("boundaries")) {
    const json& arr = array_at(r, "boundaries", "a list of boundaries");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const JsonReader b(arr[i], file, "boundaries[" + std::to_string(i) + "]");
      BoundarySpec bc;
      bc.name = b.string("name", "a boundary name", "boundary" + std::to_string(i));
      if (s.bodies.size() == 1 && !b.has("body")) {
        bc.body = 0;
      } else {
        const std::string bn =
            req_string(b, "body", "the name of the body the boundary belongs to");
        if (!body_index.count(bn)) b.fail("body", "unknown body \"" + bn + "\"");
        bc.body = body_index[bn];
      }
      bc.side = read_side(b);
      const std::string c = req_string(b, "condition", "zero_flux, temperature, flux or robin");
      if (c == "zero_flux") {
        b.only({"name", "body", "side", "condition"});
        bc.type = BoundarySpec::Type::zero_flux;
      } else if (c == "temperature") {
        b.only({"name", "body", "side", "condition", "T_C", "method"});
        bc.type = BoundarySpec::Type::temperature;
        const std::string meth = b.string("method", "\"mirror\" or \"dummy\"", "mirror");
        if (meth == "dummy")
          bc.dummy_layers = true;
        else if (meth != "mirror")
          b.fail("method",
                 "expected \"mirror\" (antisymmetric images) or \"dummy\" (fixed layers), got \"" +
                     meth + "\"");
        bc.T_C = req_number(b, "T_C", "the prescribed temperature (degC)");
      } else if (c == "flux") {
        b.only({"name", "body", "side", "condition", "q_W_m2"});
        bc.type = BoundarySpec::Type::flux;
        bc.q = req_number(b, "q_W_m2", "the heat flux into the body (W/m^2)");
      } else if (c == "robin") {
        b.only({"name", "body", "side", "condition", "h_W_m2K", "T_env_C"});
        bc.type = BoundarySpec::Type::robin;
        bc.h_c = req_positive(b, "h_W_m2K", "the heat-transfer coefficient (W/m^2/K)");
        bc.T_env_C = req_number(b, "T_env_C", "the ambient temperature (degC)");
      } else {
        b.fail("condition", "expected zero_flux, temperature, flux or robin, got \"" + c + "\"");
      }
      for (const BoundarySpec& o : s.boundaries)
        if (o.body == bc.body && o.side == bc.side)
          b.fail("side", "this side already has the boundary \"" + o.name + "\"");
      s.boundaries.push_back(bc);
    }
  }

  // initial fields (mechanical ones are in mechanical.initial)
  if (!s.thermal && !hydraulic && r.has("initial"))
    r.fail("initial", "not used without \"thermal\": give mechanical.initial");
  if (s.thermal || hydraulic) {
    const JsonReader in = req_object(r, "initial", "the initial object");
    in.only({"T_C", "regions"});
    s.T0_C = req_number(in, "T_C", "the initial temperature (degC)");
    if (in.has("regions")) {
      const json& arr = array_at(in, "regions", "a list of regions");
      for (std::size_t i = 0; i < arr.size(); ++i) {
        const JsonReader g(arr[i], file, in.key("regions[" + std::to_string(i) + "]"));
        g.only({"box_m", "T_C"});
        s.regions.push_back(
            {box(g, "box_m"), req_number(g, "T_C", "the region's temperature (degC)")});
      }
    }
  }

  // time
  {
    const JsonReader t = req_object(r, "time", "the time object");
    t.only({"end_s", "integrator", "scheme", "rk3_factor", "cfl", "max_dT_K", "dt_s",
            "newton_tol_K", "rtol", "atol_K", "output_times_s", "probe_interval_s",
            "vtu_interval_s"});
    s.end_s = ov.end_s ? *ov.end_s : req_positive(t, "end_s", "the end time (s)");
    s.integrator = ov.integrator ? *ov.integrator
                                 : t.string("integrator", "\"explicit\", \"cvode\" or \"implicit\"",
                                            "explicit");
    if (s.integrator != "explicit" && s.integrator != "cvode" && s.integrator != "implicit")
      t.fail("integrator",
             "expected \"explicit\", \"cvode\" or \"implicit\", got \"" + s.integrator + "\"");
    s.dt_s = t.number("dt_s", "the implicit heat step (s)", 0.0);
    if (s.dt_s < 0.0) t.fail("dt_s", "expected a step >= 0 (s)");
    s.newton_tol_K =
        t.number("newton_tol_K", "the implicit heat step's Newton tolerance (K)", 1e-6);
    if (!(s.newton_tol_K > 0.0 && s.newton_tol_K < 0.1))
      t.fail("newton_tol_K", "expected 0 < tolerance < 0.1 (K)");
    s.scheme = t.string("scheme", "\"euler\" or \"ssprk3\"", "euler");
    if (s.scheme != "euler" && s.scheme != "ssprk3")
      t.fail("scheme", "expected \"euler\" or \"ssprk3\", got \"" + s.scheme + "\"");
    s.rk3_factor = t.number("rk3_factor", "the SSP-RK3 step over the CFL step (-)", 1.0);
    if (!(s.rk3_factor > 0.0 && s.rk3_factor <= 2.5))
      t.fail("rk3_factor", "expected 0 < factor <= 2.5 (-)");
    s.cfl = t.number("cfl", "the CFL coefficient C_CFL (-)", 0.1);
    if (!(s.cfl > 0.0 && s.cfl <= 1.0)) t.fail("cfl", "expected 0 < C_CFL <= 1 (-)");
    s.max_dT_K = t.number("max_dT_K", "the cap on the temperature change per step (K)", 0.0);
    s.rtol = ov.rtol ? *ov.rtol : t.number("rtol", "the CVODE relative tolerance (-)", 1e-6);
    s.atol_K = t.number("atol_K", "the CVODE absolute tolerance (K)", s.rtol * 1e-2);
    if (!(s.rtol > 0.0) || !(s.atol_K > 0.0)) t.fail("rtol", "expected tolerances > 0");
    if (t.has("output_times_s")) {
      s.output_times = numbers(t, "output_times_s", "increasing output times (s)");
      if (ov.end_s)  // a shortened run keeps the output times it reaches
        std::erase_if(s.output_times, [&](double x) { return x > s.end_s; });
      if (!sorted_increasing(s.output_times))
        t.fail("output_times_s", "expected increasing output times (s)");
      for (double x : s.output_times)
        if (!(x > 0.0 && x <= s.end_s + 1e-12 * s.end_s))
          t.fail("output_times_s",
                 "expected output times in (0, end_s] (s), got " + std::to_string(x));
    }
    if (s.output_times.empty() || s.output_times.back() < s.end_s * (1 - 1e-12))
      s.output_times.push_back(s.end_s);
    s.probe_interval_s = t.number("probe_interval_s", "the probe interval (s)", s.end_s / 100.0);
    s.vtu_interval_s = t.number("vtu_interval_s", "the VTU interval (s)", 0.0);
    if (!(s.probe_interval_s > 0.0)) t.fail("probe_interval_s", "expected > 0 (s)");
    if (s.vtu_interval_s < 0.0) t.fail("vtu_interval_s", "expected >= 0 (s)");
  }

  if (hydraulic)
    read_hydraulic(r, s);
  else if (r.has("hydraulic"))
    r.fail("hydraulic", "needs \"hydraulic\" in physics");

  // outputs
  if (r.has("outputs")) {
    const JsonReader o = r.object("outputs");
    o.only({"profiles", "probes"});
    if (o.has("profiles")) {
      const json& arr = array_at(o, "profiles", "a list of profiles");
      for (std::size_t i = 0; i < arr.size(); ++i) {
        const JsonReader p(arr[i], file, o.key("profiles[" + std::to_string(i) + "]"));
        p.only({"name", "from_m", "to_m", "points"});
        ProfileSpec ps;
        ps.name = req_string(p, "name", "a profile name");
        ps.from = point(p, "from_m", "the start point [x, y] (m)");
        ps.to = point(p, "to_m", "the end point [x, y] (m)");
        ps.points = p.integer("points", "the number of points (>= 2)");
        if (ps.points < 2) p.fail("points", "expected at least 2 points");
        s.profiles.push_back(ps);
      }
    }
    if (o.has("probes")) {
      const json& arr = array_at(o, "probes", "a list of probes");
      for (std::size_t i = 0; i < arr.size(); ++i) {
        const JsonReader p(arr[i], file, o.key("probes[" + std::to_string(i) + "]"));
        p.only({"name", "at_m", "follow"});
        ProbeSpec ps;
        ps.name = req_string(p, "name", "a probe name");
        ps.at = point(p, "at_m", "the probe point [x, y] (m)");
        const std::string f = req_string(p, "follow", "\"particle\" or \"point\"");
        if (f == "particle")
          ps.follow_particle = true;
        else if (f != "point")
          p.fail("follow", "expected \"particle\" or \"point\", got \"" + f + "\"");
        s.probes.push_back(ps);
      }
    }
  }

  // reference
  if (r.has("reference")) {
    const JsonReader f = r.object("reference");
    f.only({"type", "scale_K", "length_m", "T_boundary_C", "cells"});
    ReferenceSpec ref;
    ref.type = req_string(f, "type", "conduction_series, fv_1d, advection_vga or neumann");
    if (ref.type != "conduction_series" && ref.type != "fv_1d" && ref.type != "advection_vga" &&
        ref.type != "neumann")
      f.fail("type", "expected conduction_series, fv_1d, advection_vga or neumann, got \"" +
                         ref.type + "\"");
    ref.scale_K = req_positive(f, "scale_K", "the error scale (K)");
    ref.length_m = req_positive(f, "length_m", "the slab or column length (m)");
    if (ref.type == "advection_vga" || ref.type == "neumann")
      ref.T_boundary_C = req_number(f, "T_boundary_C", "the inlet or surface temperature (degC)");
    ref.cells = f.integer("cells", "the number of finite-volume cells", 2000);
    if (ref.cells < 10) f.fail("cells", "expected at least 10 cells");
    const HeatMaterial& m0 = s.materials[0];
    if ((ref.type == "conduction_series" || ref.type == "advection_vga") &&
        (m0.mixture || m0.law.type != ConductivityLaw::Type::constant))
      f.fail("type", ref.type + " needs a constant-capacity material with a constant conductivity");
    if (ref.type == "fv_1d" && m0.mixture)
      f.fail("type", "fv_1d needs a constant-capacity material (rho_c_J_m3K)");
    if (ref.type == "neumann" && (!m0.mixture || !m0.has_curve))
      f.fail("type", "neumann needs a mixture material with a freezing curve");
    if (ref.type == "advection_vga" && !s.advection)
      f.fail("type", "advection_vga needs thermal.advection");
    if (s.profiles.empty()) f.fail("type", "a reference needs at least one profile in outputs");
    s.reference = ref;
  }
  if (mechanical != r.has("mechanical"))
    r.fail("mechanical", "expected with \"mechanical\" in physics, and only then");
  if (mechanical) s.mechanical = read_mechanical_scene(r, s, mat_index);
  if (mechanical && s.hydraulic && s.hydraulic->integrator == "implicit" &&
      !(s.hydraulic->Kl > 0.0))
    r.object("hydraulic")
        .fail(
            "Kl_Pa",
            "missing: the implicit integrator coupled to the mechanics needs a water bulk modulus "
            "(Pa); an incompressible pressure solved implicitly against the explicit solid's "
            "volume "
            "change has no bounded response and runs away (docs/sph-coupled-results.md)");
  const bool coupled = mechanical && (s.thermal || hydraulic);
  if (coupled) {
    s.coupling = read_coupling(r);
    if (s.coupling->quasi_static && !s.mechanical->driven.empty())
      r.object("coupling")
          .fail("quasi_static",
                "driven particles impose a velocity, so the displacement of a "
                "relaxation would depend on its step count; not with driven");
    if (s.coupling->failure) {
      bool known = false;
      for (const ProbeSpec& p : s.probes) known = known || p.name == s.coupling->failure->probe;
      if (!known)
        r.fail("coupling", "failure.probe: no probe named \"" + s.coupling->failure->probe +
                               "\" in outputs.probes");
    }
  } else if (r.has("coupling"))
    r.fail("coupling", "only for \"mechanical\" with \"thermal\" and/or \"hydraulic\"");
  {
    const JsonReader t = r.object("time");
    if (s.integrator == "cvode" && (hydraulic || mechanical))
      t.fail("integrator",
             "\"cvode\" integrates thermal-only scenes; with hydraulic or "
             "mechanical physics use \"explicit\" or \"implicit\" (coupled)");
    if (s.integrator == "implicit") {
      if (!s.thermal)
        t.fail("integrator", "\"implicit\" is a heat integrator: it needs \"thermal\" in physics");
      if (hydraulic && !mechanical)
        t.fail("integrator",
               "\"implicit\" heat runs in thermal-only and coupled scenes; the "
               "rigid thermal-hydraulic loop is explicit");
      if (s.stabilise)
        t.fail("integrator",
               "\"implicit\" heat does not carry the advection stabiliser "
               "(thermal.stabilisation); use \"explicit\"");
      if (!coupled && !(s.dt_s > 0.0))
        t.fail("dt_s", "missing: \"implicit\" needs the heat step dt_s > 0 (s)");
    }
  }
  if (!ov.vtu) s.vtu_interval_s = -1.0;
  return s;
}

Scene load_scene(const std::string& path, const SceneOverrides& o) {
  if (!std::filesystem::exists(path)) throw InputError(path, "", "no such scene file");
  const json j = read_json_file(path);
  return scene_from_json(j, path, o);
}

}  // namespace casmf::sph
