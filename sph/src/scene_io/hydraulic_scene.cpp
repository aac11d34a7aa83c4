// The scene's "hydraulic" object (docs/sph-scenes.md, "Hydraulic physics").
#include <cmath>
#include <filesystem>

#include "casmf/io/material.hpp"
#include "casmf/sph/scene.hpp"
#include "scene_io/readers.hpp"

namespace casmf::sph {

namespace {

// A scene boundary's name read from key (it must name one of s.boundaries).
std::string boundary_named(const Scene& s, const JsonReader& b, const std::string& key) {
  const std::string n = b.string(key, "the name of a scene boundary");
  for (const BoundarySpec& bs : s.boundaries)
    if (bs.name == n) return n;
  b.fail(key, "unknown boundary \"" + n + "\"");
  return n;
}

// hydraulic.materials: the permeability of every scene material.
void read_water_materials(const JsonReader& r, const Scene& s, HydraulicSpec& h) {
  // materials: one entry per scene material
  if (!r.has("materials")) r.fail("materials", "missing: expected permeabilities per material");
  const JsonReader m = r.object("materials");
  for (const auto& [name, v] : m.json().items()) {
    (void)v;
    bool known = false;
    for (const HeatMaterial& hm : s.materials) known = known || hm.name == name;
    if (!known) m.fail(name, "unknown material \"" + name + "\"");
  }
  for (const HeatMaterial& hm : s.materials) {
    if (!m.has(hm.name)) m.fail(hm.name, "missing: expected the permeability of this material");
    if (!(hm.porosity > 0.0))
      m.fail(hm.name,
             "hydraulic materials need a porosity: give \"porosity\" in materials." + hm.name);
    const JsonReader e = m.object(hm.name);
    e.only({"k_m_s", "k_frozen_m_s", "permeability", "Omega", "k_min_ratio"});
    HydraulicMaterial hmat;
    const std::string src =
        e.string("permeability", "\"constant\", \"material_file\" or \"impedance\"", "constant");
    if (src != "impedance")
      for (const char* k : {"Omega", "k_min_ratio"})
        if (e.has(k)) e.fail(k, "only with \"permeability\": \"impedance\"");
    if (src == "material_file") {
      if (e.has("k_m_s") || e.has("k_frozen_m_s"))
        e.fail("k_m_s", "not allowed with \"permeability\": \"material_file\"");
      if (hm.file.empty())
        e.fail("permeability", "\"material_file\" needs a material given by \"file\"");
      const Material mat = load_material(hm.file);
      if (!mat.permeability)
        e.fail("permeability", "the material file " + hm.file + " has no hydraulic permeability");
      hmat.type = PermeabilityType::material_file;
      hmat.relation = *mat.permeability;
      hmat.void_ratio = hm.porosity / (1.0 - hm.porosity);
    } else if (src == "constant") {
      if (!e.has("k_m_s")) e.fail("k_m_s", "missing: expected the hydraulic conductivity (m/s)");
      hmat.k_unfrozen = e.positive("k_m_s", "the hydraulic conductivity (m/s)");
      hmat.k_frozen = e.has("k_frozen_m_s")
                          ? e.number("k_frozen_m_s", "the frozen hydraulic conductivity (m/s)")
                          : hmat.k_unfrozen;
      if (!(hmat.k_frozen >= 0.0)) e.fail("k_frozen_m_s", "expected k >= 0 (m/s)");
    } else if (src == "impedance") {
      // k = ksat max(10^(-Omega n Si), k_min_ratio)
      if (e.has("k_frozen_m_s"))
        e.fail("k_frozen_m_s", "not allowed with \"impedance\" (k follows the ice content)");
      if (!e.has("k_m_s"))
        e.fail("k_m_s", "missing: expected ksat, the unfrozen conductivity (m/s)");
      hmat.type = PermeabilityType::impedance;
      hmat.k_unfrozen = e.positive("k_m_s", "the unfrozen hydraulic conductivity ksat (m/s)");
      if (!e.has("Omega")) e.fail("Omega", "missing: expected the impedance factor Omega (-)");
      hmat.Omega = e.number("Omega", "the impedance factor Omega (-)");
      if (!(hmat.Omega >= 0.0)) e.fail("Omega", "expected Omega >= 0 (-)");
      hmat.k_min_ratio = e.number("k_min_ratio", "the floor k_min / ksat (-)", 1e-9);
      if (!(hmat.k_min_ratio > 0.0 && hmat.k_min_ratio <= 1.0))
        e.fail("k_min_ratio", "expected 0 < k_min_ratio <= 1 (-)");
      hmat.k_frozen = hmat.k_unfrozen;
    } else {
      e.fail("permeability",
             "expected \"constant\", \"material_file\" or \"impedance\", got \"" + src + "\"");
    }
    h.materials.push_back(hmat);
  }
}

// hydraulic.boundaries: drained or impermeable faces, by scene boundary.
void read_water_boundaries(const JsonReader& r, const Scene& s, HydraulicSpec& h) {
  for (const BoundarySpec& bs : s.boundaries)
    if (bs.type == BoundarySpec::Type::temperature && bs.dummy_layers)
      r.fail("boundaries", "boundary \"" + bs.name +
                               "\" uses dummy layers; hydraulic scenes need mirrored faces");
  if (r.has("boundaries")) {
    const auto& arr = r.json().at("boundaries");
    if (!arr.is_array()) r.fail("boundaries", "expected a list of hydraulic boundaries");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const JsonReader b(arr[i], r.file(), r.key("boundaries[" + std::to_string(i) + "]"));
      b.only({"boundary", "type", "pl_Pa"});
      HydraulicBoundary hb;
      if (!b.has("boundary")) b.fail("boundary", "missing: expected a scene boundary name");
      hb.boundary = boundary_named(s, b, "boundary");
      for (const HydraulicBoundary& o : h.boundaries)
        if (o.boundary == hb.boundary)
          b.fail("boundary", "duplicate boundary \"" + o.boundary + "\"");
      const std::string t = b.string("type", "\"drained\" or \"impermeable\"");
      if (t == "drained") {
        hb.type = HydraulicBoundary::Type::drained;
        if (!b.has("pl_Pa")) b.fail("pl_Pa", "missing: expected the drained pore pressure (Pa)");
        hb.pl = b.number("pl_Pa", "the drained pore pressure (Pa)");
      } else if (t == "impermeable") {
        if (b.has("pl_Pa")) b.fail("pl_Pa", "not allowed on an impermeable boundary");
      } else {
        b.fail("type", "expected \"drained\" or \"impermeable\", got \"" + t + "\"");
      }
      h.boundaries.push_back(hb);
    }
  }
}

// hydraulic.ponding: a ponding pressure head on a boundary or on the detected surface.
void read_ponding(const JsonReader& p, const Scene& s, HydraulicSpec& h) {
  p.only({"boundary", "surface", "head_m"});
  h.ponding = true;
  h.ponding_surface = p.boolean("surface", false);
  if (h.ponding_surface) {
    if (p.has("boundary"))
      p.fail("boundary", "expected one of \"boundary\" and \"surface\": true, not both");
    if (!s.free_surface)
      p.fail("surface",
             "ponding on the surface needs thermal.free_surface (the detected surface "
             "particles, sum_j W_ij V_j < threshold)");
  } else {
    if (!p.has("boundary"))
      p.fail("boundary", "missing: expected a scene boundary name or \"surface\": true");
    h.ponding_boundary = boundary_named(s, p, "boundary");
  }
  h.ponding_head = p.number("head_m", "the ponding pressure head (m)", -0.1);
}

// hydraulic.reference: the 1D finite-volume column.
HydraulicReferenceSpec read_water_reference(const JsonReader& f, const Scene& s) {
  f.only({"type", "cells", "scale_T_K", "scale_pl_Pa", "dt_s"});
  HydraulicReferenceSpec ref;
  ref.type = f.string("type", "\"freezing_column_fv\"");
  if (ref.type != "freezing_column_fv")
    f.fail("type", "expected \"freezing_column_fv\", got \"" + ref.type + "\"");
  ref.cells = f.integer("cells", "the finite-volume cells (>= 10)", 400);
  if (ref.cells < 10) f.fail("cells", "expected at least 10 cells");
  ref.scale_T_K = f.number("scale_T_K", "the temperature error scale (K)", 1.0);
  ref.scale_pl_Pa = f.number("scale_pl_Pa", "the pore-pressure error scale (Pa)", 1e4);
  if (!(ref.scale_T_K > 0.0 && ref.scale_pl_Pa > 0.0))
    f.fail("scale_T_K", "expected error scales > 0");
  ref.dt_s = f.number("dt_s", "the reference time step (s)", 0.0);
  if (s.materials.size() != 1 || !s.materials[0].has_curve)
    f.fail("type", "freezing_column_fv needs one mixture material with a freezing curve");
  return ref;
}

}  // namespace

void read_hydraulic(const JsonReader& root, Scene& s) {
  if (!root.has("hydraulic"))
    root.fail("hydraulic", "missing: the \"hydraulic\" physics needs a hydraulic object");
  const JsonReader r = root.object("hydraulic");
  r.only({"elevation_head",
          "integrator",
          "alpha",
          "sweeps",
          "tpi_storage",
          "Kl_Pa",
          "g_m_s2",
          "rho_l_kg_m3",
          "Cs_u_1_Pa",
          "negative_pressure_stabilisation",
          "dT_tol_K",
          "thaw_front_impermeable",
          "shepard_every",
          "cfl",
          "dt_max_s",
          "materials",
          "boundaries",
          "ponding",
          "initial",
          "reference",
          "linear_tolerance",
          "linear_solver"});
  HydraulicSpec h;
  const std::string integ = r.string("integrator", "\"tpi\", \"explicit\" or \"implicit\"", "tpi");
  if (integ != "tpi" && integ != "explicit" && integ != "implicit")
    r.fail("integrator", "expected \"tpi\", \"explicit\" or \"implicit\", got \"" + integ + "\"");
  h.integrator = integ == "explicit"   ? WaterIntegrator::explicit_step
                 : integ == "implicit" ? WaterIntegrator::implicit
                                       : WaterIntegrator::tpi;
  h.linear_tolerance =
      r.number("linear_tolerance", "the relative residual of the implicit solve (-)", 1e-10);
  if (!(h.linear_tolerance > 0.0 && h.linear_tolerance < 1e-2))
    r.fail("linear_tolerance", "expected 0 < tolerance < 1e-2 (relative residual)");
  const std::string ls =
      r.string("linear_solver", "\"bicgstab_ilu0\" or \"bicgstab_diagonal\"", "bicgstab_ilu0");
  if (!parse(ls, h.linear_solver))
    r.fail("linear_solver",
           "expected \"bicgstab_ilu0\" or \"bicgstab_diagonal\", got \"" + ls + "\"");
  h.alpha = r.number("alpha", "the TPI factor alpha (-)", 0.5);
  if (!(h.alpha >= 0.0 && h.alpha <= 1.0)) r.fail("alpha", "expected 0 <= alpha <= 1 (-)");
  h.sweeps = r.integer("sweeps", "TPI sweeps per step (>= 1)", 1);
  if (h.sweeps < 1) r.fail("sweeps", "expected at least 1 sweep per step");
  const std::string ts = r.string("tpi_storage", "\"p_n\" or \"p_star\"", "p_n");
  if (ts != "p_n" && ts != "p_star")
    r.fail("tpi_storage", "expected \"p_n\" or \"p_star\", got \"" + ts + "\"");
  h.tpi_storage_pstar = ts == "p_star";
  h.Kl = r.number("Kl_Pa", "the water bulk modulus (Pa); omit for incompressible water", 0.0);
  if (r.has("Kl_Pa") && !(h.Kl > 0.0)) r.fail("Kl_Pa", "expected Kl > 0 (Pa)");
  if (h.integrator == WaterIntegrator::explicit_step && !(h.Kl > 0.0))
    r.fail("Kl_Pa", "missing: the explicit integrator needs a water bulk modulus (Pa)");
  h.g = r.number("g_m_s2", "the gravity (m/s^2)", 9.81);
  if (!(h.g >= 0.0)) r.fail("g_m_s2", "expected g >= 0 (m/s^2)");
  h.rho_l = r.number("rho_l_kg_m3", "the water density (kg/m^3)", 1000.0);
  if (!(h.rho_l > 0.0)) r.fail("rho_l_kg_m3", "expected rho_l > 0 (kg/m^3)");
  h.Cs_u = r.number("Cs_u_1_Pa", "the negative-pressure storage Cs_u (1/Pa)", 4e-6);
  if (!(h.Cs_u >= 0.0)) r.fail("Cs_u_1_Pa", "expected Cs_u >= 0 (1/Pa)");
  h.negative_pressure_stabilisation = r.boolean("negative_pressure_stabilisation", true);
  h.dT_tol = r.number("dT_tol_K", "the frozen-state tolerance dT_tol (K)", 0.0);
  if (!(h.dT_tol >= 0.0)) r.fail("dT_tol_K", "expected dT_tol >= 0 (K)");
  h.thaw_front_impermeable = r.boolean("thaw_front_impermeable", false);
  h.shepard_every = r.integer("shepard_every", "steps between Shepard filters (0: never)", 0);
  if (h.shepard_every < 0) r.fail("shepard_every", "expected >= 0 steps");
  h.cfl = r.number("cfl", "the explicit hydraulic step factor (-)", s.cfl);
  if (!(h.cfl > 0.0 && h.cfl <= 1.0)) r.fail("cfl", "expected 0 < cfl <= 1 (-)");
  h.dt_max = r.number("dt_max_s", "the largest coupled step (s)", 0.0);
  if (!(h.dt_max >= 0.0)) r.fail("dt_max_s", "expected dt_max >= 0 (s)");

  read_water_materials(r, s, h);
  read_water_boundaries(r, s, h);
  if (r.has("elevation_head") && r.json().at("elevation_head").is_string()) {
    if (r.string("elevation_head", "true, false or \"gravity\"") != "gravity")
      r.fail("elevation_head", "expected true, false or \"gravity\"");
    h.head_along_gravity = true;  // the vector is set once the mechanics is read (scene.cpp)
  } else {
    h.elevation_head = r.boolean("elevation_head", true);
  }
  if (r.has("ponding")) read_ponding(r.object("ponding"), s, h);
  if (r.has("initial")) {
    const JsonReader in = r.object("initial");
    in.only({"water_table_m", "pl_Pa"});
    h.water_table = in.has("water_table_m");
    if (h.water_table) h.water_table_y = in.number("water_table_m", "the water-table height y (m)");
    h.pl0 = in.number("pl_Pa", "the uniform pore pressure (Pa)", 0.0);
  }
  if (r.has("reference")) h.reference = read_water_reference(r.object("reference"), s);
  // (time.integrator "implicit" is checked with the physics, in scene.cpp)
  // (SSP-RK3 is for rigid scenes: the coupled ones are checked with the mechanics)
  if (s.integrator == HeatIntegrator::cvode || s.enthalpy_form)
    root.object("time").fail(
        "integrator",
        "scenes with water advance heat explicitly in the apparent-capacity form "
        "(time.integrator \"explicit\", latent_heat \"apparent\"; scheme \"euler\", or "
        "\"ssprk3\" without mechanics) or, coupled to the mechanics, by backward Euler "
        "(\"implicit\")");
  s.hydraulic = h;
}

}  // namespace casmf::sph
