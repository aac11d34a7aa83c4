// The scene file's reader, part two: boundaries, initial fields, time, outputs, reference,
// the mechanical and coupling blocks and the checks that join them (scene.cpp: part one).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"
#include "scene_io/scene_reader.hpp"

namespace casmf::sph {

using nlohmann::json;
using namespace scene_keys;

// "boundaries" of the heat problem.
void SceneReader::boundaries() {
  const json& arr = array_at(r, "boundaries", "a list of boundaries");
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const JsonReader b(arr[i], file, "boundaries[" + std::to_string(i) + "]");
    BoundarySpec bc;
    bc.name = b.string("name", "a boundary name", "boundary" + std::to_string(i));
    if (s.bodies.size() == 1 && !b.has("body")) {
      bc.body = 0;
    } else {
      const std::string bn = req_string(b, "body", "the name of the body the boundary belongs to");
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

// "initial": the temperature field (the mechanical one is in mechanical.initial).
void SceneReader::initial() {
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
}

// "time": the end, the heat integrator and its controls, the output times.
void SceneReader::time() {
  {
    const JsonReader t = req_object(r, "time", "the time object");
    t.only({"end_s", "integrator", "scheme", "rk3_factor", "cfl", "max_dT_K", "dt_s",
            "newton_tol_K", "linear_solver", "rtol", "atol_K", "output_times_s", "probe_interval_s",
            "vtu_interval_s"});
    s.end_s = ov.end_s ? *ov.end_s : req_positive(t, "end_s", "the end time (s)");
    const std::string integ =
        ov.integrator
            ? *ov.integrator
            : t.string("integrator", "\"explicit\", \"cvode\" or \"implicit\"", "explicit");
    if (integ != "explicit" && integ != "cvode" && integ != "implicit")
      t.fail("integrator",
             "expected \"explicit\", \"cvode\" or \"implicit\", got \"" + integ + "\"");
    s.integrator = integ == "cvode"      ? HeatIntegrator::cvode
                   : integ == "implicit" ? HeatIntegrator::implicit
                                         : HeatIntegrator::explicit_step;
    s.dt_s = t.number("dt_s", "the implicit heat step (s)", 0.0);
    if (s.dt_s < 0.0) t.fail("dt_s", "expected a step >= 0 (s)");
    s.newton_tol_K =
        t.number("newton_tol_K", "the implicit heat step's Newton tolerance (K)", 1e-6);
    if (!(s.newton_tol_K > 0.0 && s.newton_tol_K < 0.1))
      t.fail("newton_tol_K", "expected 0 < tolerance < 0.1 (K)");
    const std::string ls =
        t.string("linear_solver", "\"bicgstab_ilu0\" or \"bicgstab_diagonal\"", "bicgstab_ilu0");
    if (!parse(ls, s.heat_linear_solver))
      t.fail("linear_solver",
             "expected \"bicgstab_ilu0\" or \"bicgstab_diagonal\", got \"" + ls + "\"");
    const std::string scheme = t.string("scheme", "\"euler\" or \"ssprk3\"", "euler");
    if (scheme != "euler" && scheme != "ssprk3")
      t.fail("scheme", "expected \"euler\" or \"ssprk3\", got \"" + scheme + "\"");
    s.scheme = scheme == "ssprk3" ? HeatScheme::ssprk3 : HeatScheme::euler;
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
}

// "outputs": profiles and probes.
void SceneReader::outputs() {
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

// "reference" of a verification scene.
void SceneReader::reference() {
  const JsonReader f = r.object("reference");
  f.only({"type", "scale_K", "length_m", "T_boundary_C", "cells"});
  ReferenceSpec ref;
  ref.type = req_string(f, "type", "conduction_series, fv_1d, advection_vga or neumann");
  if (ref.type != "conduction_series" && ref.type != "fv_1d" && ref.type != "advection_vga" &&
      ref.type != "neumann")
    f.fail("type",
           "expected conduction_series, fv_1d, advection_vga or neumann, got \"" + ref.type + "\"");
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

// "mechanical" and "coupling", and the joins they need.
void SceneReader::coupling() {
  if (mechanical != r.has("mechanical"))
    r.fail("mechanical", "expected with \"mechanical\" in physics, and only then");
  if (mechanical) s.mechanical = read_mechanical_scene(r, s, mat_index);
  if (mechanical && s.scheme != HeatScheme::euler)
    r.object("time").fail("scheme",
                          "coupled scenes advance heat by explicit Euler (\"euler\"); "
                          "\"ssprk3\" is for thermal-only and rigid thermal-hydraulic scenes");
  if (mechanical && s.hydraulic && s.hydraulic->integrator == WaterIntegrator::implicit &&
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
}

// The heat integrator against the physics.
void SceneReader::integrator_checks() {
  const bool coupled = mechanical && (s.thermal || hydraulic);
  {
    const JsonReader t = r.object("time");
    if (s.integrator == HeatIntegrator::cvode && (hydraulic || mechanical))
      t.fail("integrator",
             "\"cvode\" integrates thermal-only scenes; with hydraulic or "
             "mechanical physics use \"explicit\" or \"implicit\" (coupled)");
    if (s.integrator == HeatIntegrator::implicit) {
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
      if (s.dispersion_correction)
        t.fail("integrator",
               "\"implicit\" heat does not carry thermal.dispersion_correction; use "
               "\"explicit\"");
      if (!coupled && !(s.dt_s > 0.0))
        t.fail("dt_s", "missing: \"implicit\" needs the heat step dt_s > 0 (s)");
    }
  }
}

}  // namespace casmf::sph
