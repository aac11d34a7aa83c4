#include "casmf/sph/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "casmf/io/output.hpp"
#include "casmf/relations/suction.hpp"
#include "casmf/sph/hydraulic_reference.hpp"
#include "casmf/sph/mechanics.hpp"
#include "consolidation_compare.hpp"
#include "integrators.hpp"
#include "outputs.hpp"

namespace casmf::sph {

namespace {

// The Robin face of detected surface particle i. The outward normal is the direction away from
// the kernel-weighted centroid of its neighbours; the particle carries one lattice column of the
// surface (one row where the surface is steeper than 45 degrees), a face of dx / max(|n_x|, |n_y|)
// over its volume dx^2, at the mean distance of such a column's top particle from the face,
// max(|n_x|, |n_y|) dx / 2 (half a spacing on a flat surface).
HeatSource surface_robin(const Model& m, std::size_t i) {
  const Particles<2>& P = m.P();
  double c[2] = {0.0, 0.0};
  for (std::int64_t k = m.nbr.offset[i]; k < m.nbr.offset[i + 1]; ++k) {
    const std::int32_t j = m.nbr.index[k];
    const double dx = P.x[0][j] - P.x[0][i], dy = P.x[1][j] - P.x[1][i];
    const double w = P.V[j] * m.kernel.W(std::hypot(dx, dy));
    c[0] += w * dx;
    c[1] += w * dy;
  }
  const double cn = std::hypot(c[0], c[1]);
  const double n_max = cn > 0.0 ? std::max(std::abs(c[0]), std::abs(c[1])) / cn : 1.0;
  HeatSource hs;
  hs.i = std::int32_t(i);
  hs.area_over_volume = 1.0 / (m.scene.dx * n_max);
  hs.robin = true;
  hs.h_c = m.scene.free_surface_h_W_m2K;
  hs.T_env = kZeroCelsius + m.scene.free_surface_T_C;
  hs.depth = 0.5 * m.scene.dx * n_max;
  return hs;
}

}  // namespace

std::unique_ptr<Model> build_model(const Scene& s) {
  auto m = std::make_unique<Model>();
  m->scene = s;
  m->h = s.h_ratio * s.dx;
  m->kernel = CubicSpline<2>(m->h);
  m->built = build_particles(m->scene);
  Particles<2>& P = m->P();
  m->nbr = build_neighbours(P, P.n_real, m->kernel.support());
  GeometryOptions go;
  go.corrected = s.corrected;
  go.max_condition = s.max_condition;
  m->geom = build_geometry(P, m->nbr, m->kernel, go);
  if (s.free_surface) {
    // T-b: prescribed temperature on detected surface particles, or with h_W_m2K a Robin
    // exchange q = h (T_C - T) through the face each of them carries (docs/sph-scenes.md)
    for (std::size_t i = 0; i < P.n_real; ++i)
      if (m->geom.shepard[i] < s.free_surface_threshold) {
        ++m->n_free_surface;
        if (s.free_surface_h_W_m2K > 0.0) {
          m->built.sources.push_back(surface_robin(*m, i));
          continue;
        }
        P.fixed_T[i] = 1;
        P.T[i] = kZeroCelsius + s.free_surface_T_C;
      }
  }
  HeatOptions<2> ho;
  ho.first_order_correction = s.first_order_correction;
  ho.advection = s.advection;
  ho.q = s.q;
  ho.seepage_velocity = s.seepage_velocity;
  ho.stabilise = s.stabilise;
  ho.delta0 = s.delta0;
  ho.h = m->h;
  ho.dx = s.dx;
  m->heat =
      std::make_unique<HeatKernel<2>>(P, m->nbr, m->geom, m->scene.materials, ho, m->built.sources);
  m->heat->properties();
  if (s.hydraulic) build_hydraulic(*m);
  if (s.coupling) build_coupled(*m);
  return m;
}

Model::~Model() = default;

StepLimits step_limits(const Model& m) {
  StepLimits L;
  const auto& P = m.P();
  const double h2 = m.h * m.h;
  double band = INFINITY;
  for (const HeatMaterial& hm : m.scene.materials) band = std::min(band, hm.band_K());
  for (std::size_t i = 0; i < P.n_real; ++i) {
    if (P.fixed_T[i]) continue;
    const double C = m.heat->C_eff[i];
    L.heat = std::min(L.heat, h2 * C / P.lambda[i]);
    if (m.scene.advection) {
      const auto w = m.heat->w(i);
      const double wn = std::hypot(w[0], w[1]);
      if (wn > 0) L.advection = std::min(L.advection, m.h * C / wn);
    }
  }
  L.heat *= m.scene.cfl;
  L.advection *= m.scene.cfl;
  L.dt = std::min(L.heat, L.advection);
  L.binding = L.advection < L.heat ? "advection" : "heat";
  L.max_dT_K = m.scene.max_dT_K > 0.0 ? m.scene.max_dT_K : 0.25 * band;
  return L;
}

double cap_temperature_change(const Model& m, const std::vector<double>& r, double cap_K,
                              double dt) {
  if (!std::isfinite(cap_K)) return dt;
  const auto& P = m.P();
  double rmax = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (!P.fixed_T[i]) rmax = std::max(rmax, std::abs(r[i]) / m.heat->C_app[i]);
  return rmax > 0.0 ? std::min(dt, cap_K / rmax) : dt;
}

double interpolate(const Model& m, const std::vector<double>& f, double x, double y) {
  const auto& P = m.P();
  const double tol2 = 1e-12 * m.scene.dx * m.scene.dx, r2max = 4.0 * m.h * m.h;
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double dx = P.x[0][i] - x, dy = P.x[1][i] - y, d2 = dx * dx + dy * dy;
    if (d2 < tol2 && P.kind[i] == Kind::real) return f[i];
    if (d2 >= r2max) continue;
    const double w = P.V[i] * m.kernel.W(std::sqrt(d2));
    num += w * f[i];
    den += w;
  }
  return den > 0 ? num / den : NAN;
}

double total_enthalpy(const Model& m) {
  const auto& P = m.P();
  double e = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i)
    e += P.V[i] * m.scene.materials[P.material[i]].enthalpy(P.T[i]);
  return e;
}

// ---- references ----

Reference::Reference(const Scene& s, double y) : s_(s) {
  if (!s.reference) return;
  const double L = s.reference->length_m;
  std::set<double> cuts{0.0, L};
  for (const InitialRegion& r : s.regions)
    for (double c : {r.box[0], r.box[2]})
      if (c > 0 && c < L) cuts.insert(c);
  for (auto it = cuts.begin(); std::next(it) != cuts.end(); ++it) {
    const double a = *it, b = *std::next(it);
    init_.push_back({a, b, initial_T_C(s, 0.5 * (a + b), y)});
  }
  if (s.reference->type == "neumann") {
    const HeatMaterial& M = s.materials[0];
    const FreezingCurve& c = M.curve;
    const double Tfrozen = c.type == SfccType::linear ? c.Tm - 1.0 : c.cc.Tf - 20.0;
    const double Sr_f = c.from_temperature(Tfrozen).Sr;
    neumann_.Ts = s.reference->T_boundary_C;
    neumann_.T0 = s.T0_C;
    neumann_.Tf = front_temperature_C();
    neumann_.lambda_f = M.props.conductivity(M.porosity, Sr_f);
    neumann_.C_f = M.props.heat_capacity(M.porosity, Sr_f);
    neumann_.lambda_u = M.props.conductivity(M.porosity, 1.0);
    neumann_.C_u = M.props.heat_capacity(M.porosity, 1.0);
    // latent heat per volume: Lf times the integral of eps dSr from Sr_f to 1 (closed form)
    const double rl = M.props.rho_l, ri = M.props.rho_i, n = M.porosity;
    auto phi = [&](double Sr) {
      return n * rl * ri / (rl - ri) * std::log(rl * Sr + ri * (1.0 - Sr));
    };
    neumann_.L_v = c.cc.Lf * (phi(1.0) - phi(Sr_f));
    neumann_.solve();
  }
}

double Reference::front_temperature_C() const {
  const FreezingCurve& c = s_.materials[0].curve;
  const double Tm = c.type == SfccType::linear ? c.Tm : c.cc.Tf;
  return 0.5 * (c.cc.Tf + Tm) - kZeroCelsius;
}

double Reference::front(double t) const {
  return neumann_.front(t);
}

double Reference::operator()(double x, double t) {
  if (!s_.reference) return NAN;
  const ReferenceSpec& r = *s_.reference;
  const HeatMaterial& M = s_.materials[0];
  if (r.type == "conduction_series")
    return conduction_series(init_, r.length_m, M.law.a / M.rho_c, x, t);
  if (r.type == "fv_1d") {
    if (t != cached_t_) {
      fv_ = fv_conduction(init_, r.length_m, M.rho_c, M.law, r.cells, t, t / 2000.0);
      cached_t_ = t;
    }
    return fv_sample(fv_, r.length_m, x);
  }
  if (r.type == "advection_vga") {
    const double w = M.rho_c_adv * s_.q[0];
    return s_.T0_C + advection_vga(x, t, M.rho_c, w, M.law.a, r.length_m, r.T_boundary_C - s_.T0_C);
  }
  if (r.type == "neumann") return neumann_.T(x, t);
  return NAN;
}

// ---- the run ----

namespace {

using Clock = std::chrono::steady_clock;

struct Events {
  std::vector<double> times;
  std::vector<int> flags;  // 1 output (profiles+vtu), 2 probes, 4 vtu
};

Events make_events(const Scene& s) {
  std::map<double, int> ev;
  auto add = [&](double t, int f) {
    // merge times closer than a relative 1e-12
    for (auto& [k, v] : ev)
      if (std::abs(k - t) <= 1e-12 * std::max(1.0, s.end_s)) {
        v |= f;
        return;
      }
    ev[t] |= f;
  };
  for (double t : s.output_times) add(t, 1);
  if (!s.probes.empty()) {
    const long n = std::lround(std::floor(s.end_s / s.probe_interval_s + 1e-9));
    for (long k = 1; k <= n; ++k) add(k * s.probe_interval_s, 2);
    add(s.end_s, 2);
  }
  if (s.vtu_interval_s > 0.0) {
    const long n = std::lround(std::floor(s.end_s / s.vtu_interval_s + 1e-9));
    for (long k = 1; k <= n; ++k) add(k * s.vtu_interval_s, 4);
  }
  Events e;
  for (auto& [t, f] : ev) {
    e.times.push_back(t);
    e.flags.push_back(f);
  }
  return e;
}

}  // namespace

RunResult run(Model& m, const RunOptions& o) {
  const Scene& s = m.scene;
  RunResult res;
  OutputWriter out(m, o.out_dir);
  Provenance prov("sph", o.argv);
  prov.set_threads(omp_get_max_threads());
  if (!o.out_dir.empty()) {
    prov.add_input(s.file, o.out_dir);
    for (const HeatMaterial& hm : s.materials)
      if (!hm.file.empty()) prov.add_input(hm.file, o.out_dir);
  }
  const Events ev = make_events(s);
  std::vector<std::unique_ptr<Reference>> refs;
  for (const ProfileSpec& p : s.profiles) refs.push_back(std::make_unique<Reference>(s, p.from[1]));

  m.heat->properties();
  res.energy_initial = total_enthalpy(m);

  struct Kept {
    std::size_t profile;
    double t;
    std::vector<double> T;
  };
  std::vector<Kept> kept;
  HydraulicComparison hcmp;
  ConsolidationComparison ccmp(m);
  if (o.restart.empty()) {  // a restarted run writes from its restart time on
    out.profiles(0.0);
    out.probes(0.0);
    out.vtu(0.0);
    ccmp.record_probes(m, 0.0);
  }
  const auto t0 = Clock::now();
  auto last_progress = t0;
  auto on_event = [&](std::size_t k, double t) {
    const int f = ev.flags[k];
    if (f & 1) {
      out.profiles(t);
      if (m.hydro && !m.mech) hcmp.record(m, t);
      if (ccmp.active()) ccmp.record(m, t);
      // profile temperatures are kept; errors are computed after the timed loop
      const auto vals = out.field_values();
      for (std::size_t p = 0; p < s.profiles.size() && s.reference; ++p) {
        const ProfileSpec& ps = s.profiles[p];
        std::vector<double> T(ps.points);
        for (int q = 0; q < ps.points; ++q) {
          const double f_ = double(q) / (ps.points - 1);
          T[q] = interpolate(m, vals[0], ps.from[0] + f_ * (ps.to[0] - ps.from[0]),
                             ps.from[1] + f_ * (ps.to[1] - ps.from[1]));
        }
        kept.push_back({p, t, std::move(T)});
      }
    }
    if (f & 2) {
      out.probes(t);
      ccmp.record_probes(m, t);
    }
    if (f & 5) out.vtu(t);
  };
  // rates and ETA from the first report on, so that a restarted run counts its own work only
  double t_first = -1.0;
  long steps_first = 0;
  auto tp0 = t0;
  auto progress = [&](double t, long steps) {
    if (!o.progress) return;
    const auto now = Clock::now();
    if (t_first < 0.0) {
      t_first = t;
      steps_first = steps;
      tp0 = now;
      return;
    }
    const double el = std::chrono::duration<double>(now - tp0).count();
    if (el < 3.0 || std::chrono::duration<double>(now - last_progress).count() < 2.0) return;
    last_progress = now;
    const double eta = t > t_first ? el * (s.end_s - t) / (t - t_first) : 0.0;
    const bool hours = s.end_s > 7200.0;  // long runs report simulated hours
    std::fprintf(stderr,
                 "\rsph %s: t = %.4g / %.4g %s, %ld steps, %.3g particle-steps/s, ETA %.0f s   ",
                 s.name.c_str(), hours ? t / 3600.0 : t, hours ? s.end_s / 3600.0 : s.end_s,
                 hours ? "h" : "s", steps, double(steps - steps_first) * m.P().n_real / el, eta);
  };

  if (m.mech) {
    run_coupled(m, ev.times, on_event, progress, res, o);
  } else if (s.hydraulic) {
    run_rigid_thm(m, ev.times, on_event, progress, res);
  } else if (s.integrator == "cvode") {
    run_cvode(m, ev.times, on_event, progress, res);
  } else if (s.integrator == "implicit") {
    run_implicit_heat(m, ev.times, on_event, progress, res);
  } else {
    run_explicit(m, ev.times, on_event, progress, res);
  }
  res.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (o.progress && res.wall_s > 3.0) std::fprintf(stderr, "\n");
  res.energy_final = total_enthalpy(m);
  std::ostringstream refcsv;
  refcsv.precision(10);
  refcsv << "profile,time,x,y,T_C\n";
  for (const Kept& k : kept) {
    const ProfileSpec& ps = s.profiles[k.profile];
    ProfileError e;
    e.profile = ps.name;
    e.time = k.t;
    double sq = 0.0, ref_hi = -INFINITY, ref_lo = INFINITY, hi = -INFINITY, lo = INFINITY;
    const bool neumann = s.reference->type == "neumann";
    const double Tfront = neumann ? refs[k.profile]->front_temperature_C() : 0.0;
    for (int q = 0; q < ps.points; ++q) {
      const double f_ = double(q) / (ps.points - 1);
      const double x = ps.from[0] + f_ * (ps.to[0] - ps.from[0]);
      const double ref = (*refs[k.profile])(x, k.t);
      refcsv << ps.name << "," << k.t << "," << x << ","
             << ps.from[1] + f_ * (ps.to[1] - ps.from[1]) << "," << ref << "\n";
      const double d = (k.T[q] - ref) / s.reference->scale_K;
      ref_hi = std::max(ref_hi, ref);
      ref_lo = std::min(ref_lo, ref);
      hi = std::max(hi, k.T[q]);
      lo = std::min(lo, k.T[q]);
      e.e_inf = std::max(e.e_inf, std::abs(d));
      sq += d * d;
      if (neumann && std::isnan(e.front) && q > 0 &&
          (k.T[q - 1] - Tfront) * (k.T[q] - Tfront) <= 0 && k.T[q - 1] != k.T[q]) {
        const double xp = x - (ps.to[0] - ps.from[0]) / (ps.points - 1);
        e.front = xp + (Tfront - k.T[q - 1]) / (k.T[q] - k.T[q - 1]) * (x - xp);
      }
    }
    e.e_2 = std::sqrt(sq / ps.points);
    e.overshoot = std::max(0.0, hi - ref_hi) / s.reference->scale_K;
    e.undershoot = std::max(0.0, ref_lo - lo) / s.reference->scale_K;
    if (neumann) e.front_ref = refs[k.profile]->front(k.t);
    res.max_e_inf = std::max(res.max_e_inf, e.e_inf);
    res.max_e_2 = std::max(res.max_e_2, e.e_2);
    res.errors.push_back(e);
  }

  nlohmann::json j;
  j["scene"] = s.name;
  j["particles"] = {{"real", m.P().n_real},
                    {"mirror", m.built.n_mirror},
                    {"dummy", m.built.n_dummy},
                    {"free_surface_fixed", m.n_free_surface},
                    {"L_fallback", m.geom.n_fallback},
                    {"bytes_per_particle", m.P().bytes_per_particle()}};
  j["neighbours_per_particle"] = {{"mean", m.nbr.mean()}, {"max", m.nbr.max()}};
  j["dx_m"] = s.dx;
  j["h_m"] = m.h;
  j["integrator"] = s.integrator;
  if (s.integrator == "cvode")
    j["cvode"] = {{"rtol", s.rtol}, {"atol_K", s.atol_K}, {"rhs_evaluations", res.rhs_evals}};
  if (s.integrator == "implicit") {
    const ImplicitHeatCounters& c = m.heat_implicit;
    j["implicit_heat"] = {
        {"dt_s", m.mech ? nlohmann::json("the macro step") : nlohmann::json(s.dt_s)},
        {"newton_tol_K", s.newton_tol_K},
        {"steps", c.steps},
        {"newton_iterations_mean", c.steps > 0 ? double(c.newton_iterations) / c.steps : 0.0},
        {"newton_iterations_max", c.newton_max},
        {"line_search_cuts", c.line_search_cuts},
        {"step_splits", c.splits},
        {"linear_solver", c.linear.summary()}};
  }
  j["steps"] = res.steps;
  j["simulated_time_s"] = res.sim_time;
  j["wall_time_s"] = res.wall_s;
  j["time_per_step_s"] = res.steps ? res.wall_s / res.steps : 0.0;
  j["particle_steps_per_second"] =
      res.wall_s > 0 ? double(res.steps) * m.P().n_real / res.wall_s : 0.0;
  j["energy"] = {{"initial_J_per_m", res.energy_initial},
                 {"final_J_per_m", res.energy_final},
                 {"relative_change", (res.energy_final - res.energy_initial) /
                                         std::max(1e-300, std::abs(res.energy_initial))}};
  if (s.reference) {
    nlohmann::json e = nlohmann::json::array();
    for (const ProfileError& pe : res.errors) {
      nlohmann::json x = {{"profile", pe.profile},     {"time_s", pe.time},
                          {"e_inf", pe.e_inf},         {"e_2", pe.e_2},
                          {"overshoot", pe.overshoot}, {"undershoot", pe.undershoot}};
      if (!std::isnan(pe.front_ref)) {
        x["front_m"] = std::isnan(pe.front) ? nlohmann::json() : nlohmann::json(pe.front);
        x["front_ref_m"] = pe.front_ref;
      }
      e.push_back(x);
    }
    j["reference"] = {{"type", s.reference->type},
                      {"scale_K", s.reference->scale_K},
                      {"errors", e},
                      {"max_e_inf", res.max_e_inf},
                      {"max_e_2", res.max_e_2}};
  }
  if (m.hydro) {
    const double M1 = m.hydro->water_mass(m.heat->Sr),
                 Min = m.hydro->inflow_volume * s.materials[0].props.rho_l;
    j["hydraulic"] = {
        {"integrator", s.hydraulic->integrator},
        {"sweeps", m.hydro->sweeps_done},
        {"kernel_wall_s", m.hydro->wall_s},
        {"particle_sweeps_per_second",
         m.hydro->wall_s > 0 ? double(m.hydro->sweeps_done) * m.P().n_real / m.hydro->wall_s : 0.0},
        {"water_mass_initial_kg_per_m", m.hydro->mass0},
        {"water_mass_final_kg_per_m", M1},
        {"inflow_kg_per_m", Min},
        {"mass_balance_error_kg_per_m", M1 - m.hydro->mass0 - Min},
        {"reference_errors", hcmp.finish(m)}};
    if (s.hydraulic->integrator == "implicit")
      j["hydraulic"]["linear_solver"] = m.hydro->linear.summary();
  }
  if (m.mech) j["coupled"] = res.coupled;
  if (ccmp.active()) j["consolidation_reference"] = ccmp.finish();
  j["provenance"] = prov.finish();
  res.summary = j;
  if (!o.out_dir.empty()) {
    const std::filesystem::path dir(o.out_dir);
    if (s.reference) write_file_atomic((dir / "reference.csv").string(), refcsv.str());
    if (ccmp.active())
      write_file_atomic((dir / "consolidation_reference.csv").string(), ccmp.csv());
    write_file_atomic((dir / "summary.json").string(), j.dump(2) + "\n");
    if (o.figures && (!s.profiles.empty() || m.mech)) {
      const std::string py = "/usr/bin/python3";
      if (!std::filesystem::exists(py)) {
        std::fprintf(stderr, "note: %s is missing; no figures written\n", py.c_str());
      } else {
        const std::string cmd = py + " " + CASMF_SPH_SCRIPTS_DIR + "/plot_profiles.py " +
                                dir.string() + " > /dev/null 2>&1";
        if (!s.profiles.empty() && std::system(cmd.c_str()) != 0)
          std::fprintf(stderr, "note: plot_profiles.py failed (matplotlib?); no figures written\n");
        const std::string cc = py + " " + CASMF_SPH_SCRIPTS_DIR + "/plot_consolidation.py " +
                               dir.string() + " > /dev/null 2>&1";
        if (ccmp.active() && std::system(cc.c_str()) != 0)
          std::fprintf(stderr, "note: plot_consolidation.py failed; no consolidation.png\n");
        for (const char* script : {"plot_fields.py", "plot_probes.py"}) {
          if (!m.mech) break;  // coupled runs: field snapshots and monitoring series
          const std::string c2 = py + " " + CASMF_SPH_SCRIPTS_DIR + "/" + script + " " +
                                 dir.string() + " > /dev/null 2>&1";
          if (std::system(c2.c_str()) != 0)
            std::fprintf(stderr, "note: %s failed; its figure is missing\n", script);
        }
      }
    }
  }
  return res;
}

}  // namespace casmf::sph
