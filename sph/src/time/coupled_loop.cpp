// Coupled thermo-hydro-mechanical scenes: the solid particle set and the double-scale time loop
// (coupling.hpp). The heat and pore-water kernels run on the model's particles (real particles
// plus their mirrors); the mechanics runs on its own set (the same real particles, in the same
// order, plus walls and load particles). After every macro step the real positions and volumes
// are copied across and the mirrors reflected again; the neighbour list and pair geometry of
// the heat and water kernels are rebuilt once particles have moved a fraction of dx.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "casmf/io/input_error.hpp"
#include "casmf/sph/checkpoint.hpp"
#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"
#include "time/integrators.hpp"

namespace casmf::sph {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A mirror's position is its source reflected across one or two axis-aligned planes, found
// from the positions at build time.
struct MirrorMap {
  std::vector<std::array<std::int8_t, 2>> flip;  // per particle beyond n_real: reflected axes
  std::vector<std::array<double, 2>> plane;
};

MirrorMap mirror_map(const Particles<2>& P, double dx) {
  MirrorMap mm;
  const std::size_t n = P.n_real, N = P.size();
  mm.flip.assign(N - n, {0, 0});
  mm.plane.assign(N - n, {0.0, 0.0});
  for (std::size_t i = n; i < N; ++i) {
    if (P.kind[i] != Kind::mirror) continue;
    const std::int32_t s = P.source[i];
    for (int c = 0; c < 2; ++c)
      if (std::abs(P.x[c][i] - P.x[c][s]) > 1e-9 * dx) {
        mm.flip[i - n][c] = 1;
        mm.plane[i - n][c] = 0.5 * (P.x[c][i] + P.x[c][s]);
      }
  }
  return mm;
}

// Real positions and volumes from the solid; mirrors follow their sources.
void sync_positions(Model& m, const MirrorMap& mm) {
  Particles<2>& P = m.P();
  const Particles<2>& Q = m.solid->P();
  const std::size_t n = P.n_real, N = P.size();
  for (std::size_t i = 0; i < n; ++i) {
    P.x[0][i] = Q.x[0][i];
    P.x[1][i] = Q.x[1][i];
    P.V[i] = Q.V[i];
  }
  for (std::size_t i = n; i < N; ++i) {
    if (P.kind[i] != Kind::mirror) continue;
    const std::int32_t s = P.source[i];
    for (int c = 0; c < 2; ++c)
      P.x[c][i] = mm.flip[i - n][c] ? 2.0 * mm.plane[i - n][c] - P.x[c][s] : P.x[c][s];
    P.V[i] = P.V[s];
  }
}

void rebuild_geometry(Model& m) {
  m.nbr = build_neighbours(m.P(), m.P().n_real, m.kernel.support());
  GeometryOptions go;
  go.corrected = m.scene.corrected;
  go.max_condition = m.scene.max_condition;
  m.geom = build_geometry(m.P(), m.nbr, m.kernel, go);
}

}  // namespace

namespace {

// The pore water's largest stiffness on the solid, Kl / n of the least porous material: the
// stress carries Sr pl, and Sr f / C = (Sr + eta (1 - Sr)) Kl / n <= Kl / n (Cs_u only lowers
// it), so no state stiffens the solid beyond this.
double pore_modulus_bound(const Scene& sc) {
  double n_min = 1.0;
  for (const HeatMaterial& hm : sc.materials)
    if (hm.porosity > 0.0) n_min = std::min(n_min, hm.porosity);
  return sc.hydraulic && sc.hydraulic->Kl > 0.0 ? sc.hydraulic->Kl / n_min : 0.0;
}

}  // namespace

void build_coupled(Model& m) {
  const Particles<2>& P = m.P();
  auto s = std::make_unique<Model>();
  s->scene = m.scene;
  s->h = m.h;
  s->kernel = m.kernel;
  Particles<2>& Q = s->built.P;
  Q.allocate_thermal();
  for (std::size_t i = 0; i < P.n_real; ++i) {
    Q.add(P.pos(i), P.V[i], Kind::real, -1, P.material[i]);
    Q.T[i] = P.T[i];
  }
  Q.n_real = P.n_real;
  m.solid = std::move(s);
  m.mech = std::make_unique<Mechanics>(*m.solid);
  // explicit water holds pl through the solid steps but its waves are undrained all the same
  const Scene& sc = m.scene;
  if (sc.hydraulic && sc.hydraulic->integrator == "explicit")
    m.mech->set_pore_modulus(pore_modulus_bound(sc));
}

namespace {

// The loop state that is not in the fields (a checkpoint holds it).
struct LoopState {
  double t = 0.0, S = 1.0, next_checkpoint = INFINITY;
  long steps = 0, mech_steps = 0, rebuilds = 0, quiet = 0;
  std::array<std::vector<double>, 2> x_geom;  // heat/water positions at the last rebuild
  std::vector<double> V_geom;                 // and volumes (the pair geometry holds V_j)
  // failure monitor
  double u_prev[2] = {0.0, 0.0};
  double failure_t = NAN, arrest_t = NAN, rate_max = 0.0;
  // quasi-static mechanics: macro steps that did not settle, the first one's end, the most
  // relaxation steps of a macro step
  long qs_unsettled = 0, qs_steps_max = 0;
  double qs_first_unsettled_t = NAN;
};

std::string state_dump(const Model& m, std::size_t i) {
  const Particles<2>& P = m.P();
  const MechFields& F = m.mech->fields();
  std::ostringstream o;
  o.precision(10);
  o << "particle " << i << " at (" << P.x[0][i] << ", " << P.x[1][i]
    << ") m: T = " << P.T[i] - kZeroCelsius << " degC";
  if (m.hydro) o << ", pl = " << m.hydro->pl[i] << " Pa";
  o << ", v = (" << F.v[0][i] << ", " << F.v[1][i] << ") m/s, u = (" << F.u[0][i] << ", "
    << F.u[1][i] << ") m, sig* = [";
  for (int k = 0; k < 6; ++k) o << (k ? ", " : "") << F.state[i].sig[k];
  o << "] Pa, p0* = " << F.state[i].p0 << " Pa, eq_p = " << F.state[i].eq_p;
  return o.str();
}

// NaN or runaway particles stop the run with the first offender's state.
void check_state(const Model& m, double t, double v_max) {
  const Particles<2>& P = m.P();
  const MechFields& F = m.mech->fields();
  for (std::size_t i = 0; i < P.n_real; ++i) {
    const double v = std::hypot(F.v[0][i], F.v[1][i]);
    const bool bad = !std::isfinite(P.T[i]) || !std::isfinite(v) ||
                     !std::isfinite(F.state[i].sig[0] + F.state[i].sig[1]) ||
                     (m.hydro && !std::isfinite(m.hydro->pl[i]));
    if (bad || v > v_max)
      throw std::runtime_error(
          std::string(bad ? "a non-finite value" : "a runaway particle") +
          " at t = " + std::to_string(t) + " s: " + state_dump(m, i) +
          (bad ? "" : " (coupling.runaway_velocity_m_s = " + std::to_string(v_max) + ")"));
  }
}

std::size_t probe_particle(const Model& m, const std::string& name) {
  const Particles<2>& P = m.P();
  for (const ProbeSpec& p : m.scene.probes) {
    if (p.name != name) continue;
    double best = INFINITY;
    std::size_t bi = 0;
    for (std::size_t i = 0; i < P.n_real; ++i) {
      const double d = std::hypot(P.x[0][i] - p.at[0], P.x[1][i] - p.at[1]);
      if (d < best) best = d, bi = i;
    }
    return bi;
  }
  return 0;
}

void save_checkpoint(const Model& m, const LoopState& ls, const std::string& path) {
  const Particles<2>& P = m.P();
  CheckpointWriter w(nlohmann::json{{"scene", m.scene.name},
                                    {"scene_file", m.scene.file},
                                    {"threads", omp_get_max_threads()},
                                    {"t_s", ls.t},
                                    {"macro_steps", ls.steps}});
  w.add("threads", std::int64_t{omp_get_max_threads()});
  w.add("n_real", std::int64_t(P.n_real));
  w.add("n_solid", std::int64_t(m.mech->fields().mode.size()));
  w.add("loop.t", ls.t);
  w.add("loop.S", ls.S);
  w.add("loop.next_checkpoint", ls.next_checkpoint);
  w.add("loop.steps", std::int64_t{ls.steps});
  w.add("loop.mech_steps", std::int64_t{ls.mech_steps});
  w.add("loop.rebuilds", std::int64_t{ls.rebuilds});
  w.add("loop.quiet", std::int64_t{ls.quiet});
  w.add("loop.x_geom", ls.x_geom[0]);
  w.add("loop.y_geom", ls.x_geom[1]);
  w.add("loop.V_geom", ls.V_geom);
  w.add("loop.u_prev", std::vector<double>{ls.u_prev[0], ls.u_prev[1]});
  w.add("loop.failure", std::vector<double>{ls.failure_t, ls.arrest_t, ls.rate_max});
  w.add("loop.quasi_static", std::vector<double>{double(ls.qs_unsettled), double(ls.qs_steps_max),
                                                 ls.qs_first_unsettled_t});
  w.add("heat.x", P.x[0]);
  w.add("heat.y", P.x[1]);
  w.add("heat.V", P.V);
  w.add("heat.T", P.T);
  const ImplicitHeatCounters& hc = m.heat_implicit;
  std::vector<double> hv{double(hc.steps), double(hc.newton_iterations), double(hc.newton_max),
                         double(hc.line_search_cuts), double(hc.splits)};
  for (double x : hc.linear.pack()) hv.push_back(x);
  w.add("heat.implicit", hv);
  if (m.hydro) {
    const HydraulicKernel& W = *m.hydro;
    w.add("water.pl", W.pl);
    w.add("water.pl_prev", W.pl_prev);
    w.add("water.pl_init", W.pl_init);
    w.add("water.scalars", std::vector<double>{W.inflow_volume, W.stored_volume, W.mass0});
    w.add("water.sweeps", std::int64_t{W.sweeps_done});
    w.add("water.linear", W.linear.pack());
  }
  m.mech->save(w);
  w.write(path);
}

LoopState load_checkpoint(Model& m, const std::string& path) {
  const CheckpointReader r(path);
  Particles<2>& P = m.P();
  std::int64_t threads = 0, n_real = 0, n_solid = 0, v = 0;
  r.get("threads", threads);
  r.get("n_real", n_real);
  r.get("n_solid", n_solid);
  if (std::size_t(n_real) != P.n_real || std::size_t(n_solid) != m.mech->fields().mode.size())
    throw InputError(
        path, "n_real",
        "the checkpoint has " + std::to_string(n_real) + " real and " + std::to_string(n_solid) +
            " solid particles, the scene " + std::to_string(P.n_real) + " and " +
            std::to_string(m.mech->fields().mode.size()) + " (a different scene or resolution)");
  if (threads != omp_get_max_threads())
    std::fprintf(stderr,
                 "note: the checkpoint was written with %lld threads, this run has %d: the "
                 "continuation is not bit for bit the uninterrupted run\n",
                 static_cast<long long>(threads), omp_get_max_threads());
  LoopState ls;
  r.get("loop.t", ls.t);
  r.get("loop.S", ls.S);
  r.get("loop.next_checkpoint", ls.next_checkpoint);
  r.get("loop.steps", v), ls.steps = long(v);
  r.get("loop.mech_steps", v), ls.mech_steps = long(v);
  r.get("loop.rebuilds", v), ls.rebuilds = long(v);
  r.get("loop.quiet", v), ls.quiet = long(v);
  r.get("loop.x_geom", ls.x_geom[0], P.size());
  r.get("loop.y_geom", ls.x_geom[1], P.size());
  r.get("loop.V_geom", ls.V_geom, P.size());
  std::vector<double> u, f;
  r.get("loop.u_prev", u, 2);
  r.get("loop.failure", f, 3);
  ls.u_prev[0] = u[0], ls.u_prev[1] = u[1];
  ls.failure_t = f[0], ls.arrest_t = f[1], ls.rate_max = f[2];
  if (r.has("loop.quasi_static")) {  // absent in checkpoints written before the option
    r.get("loop.quasi_static", f, 3);
    ls.qs_unsettled = long(f[0]), ls.qs_steps_max = long(f[1]), ls.qs_first_unsettled_t = f[2];
  }
  std::array<std::vector<double>, 2> x;
  r.get("heat.x", x[0], P.size());
  r.get("heat.y", x[1], P.size());
  r.get("heat.V", P.V, P.size());
  r.get("heat.T", P.T, P.size());
  if (r.has("heat.implicit")) {  // absent in checkpoints written before implicit heat
    std::vector<double> h;
    r.get("heat.implicit", h, 10);
    ImplicitHeatCounters& hc = m.heat_implicit;
    hc.steps = long(h[0]), hc.newton_iterations = long(h[1]), hc.newton_max = long(h[2]);
    hc.line_search_cuts = long(h[3]), hc.splits = long(h[4]);
    hc.linear.unpack(std::vector<double>(h.begin() + 5, h.end()));
  }
  if (m.hydro) {
    HydraulicKernel& W = *m.hydro;
    r.get("water.pl", W.pl, P.size());
    r.get("water.pl_prev", W.pl_prev, P.size());
    r.get("water.pl_init", W.pl_init, P.size());
    std::vector<double> sc;
    r.get("water.scalars", sc, 3);
    W.inflow_volume = sc[0], W.stored_volume = sc[1], W.mass0 = sc[2];
    r.get("water.sweeps", v), W.sweeps_done = long(v);
    std::vector<double> lin;
    r.get("water.linear", lin, 5);
    W.linear.unpack(lin);
  }
  m.mech->load(r);
  // the heat/water geometry as it was last built, then the current positions and volumes
  const std::vector<double> V = P.V;
  P.x = ls.x_geom;
  P.V = ls.V_geom;
  rebuild_geometry(m);
  P.x = x;
  P.V = V;
  return ls;
}

}  // namespace

void run_coupled(Model& m, const std::vector<double>& times, const EventFn& on_event,
                 const ProgressFn& progress, RunResult& res, const RunOptions& o) {
  Particles<2>& P = m.P();
  const Scene& s = m.scene;
  const CouplingSpec& cs = *s.coupling;
  Mechanics& mech = *m.mech;
  MechFields& F = mech.fields();
  HeatKernel<2>& H = *m.heat;
  HydraulicKernel* W = m.hydro.get();
  const std::size_t n = P.n_real, Nm = F.mode.size();
  const bool thermal = s.thermal;
  const bool implicit_heat = s.integrator == "implicit";
  const std::optional<QuasiStatic>& qs = cs.quasi_static;
  const ImplicitHeatOptions heat_opt = implicit_heat_options(s);
  const std::string wint = W ? s.hydraulic->integrator : "";
  const bool undrained = wint == "implicit";
  std::vector<double> und;
  // the mechanics holds a pointer to und for the run only, also when the run throws
  struct UndrainedGuard {
    Mechanics& m;
    ~UndrainedGuard() { m.set_undrained(nullptr); }
  } guard{mech};
  if (undrained) mech.set_undrained(&und);  // the undrained split (thm step below)
  const MirrorMap mirrors = mirror_map(P, s.dx);
  std::vector<double> r, Sr_old, T_old(n), div(n, 0.0);
  std::vector<std::uint8_t> frozen_old;
  std::vector<std::pair<double, double>> S_history;

  LoopState ls;
  long loading_steps = 0;
  if (!o.restart.empty()) ls = load_checkpoint(m, o.restart);
  H.properties();
  if (W) {
    W->update_state(P.T, H.Sr);
    W->div_vs = div.data();
    for (std::size_t i = 0; i < n; ++i) F.pl[i] = W->pl[i];
    mech.copy_partner_stress();
  }
  if (o.restart.empty()) {
    // the stage before t = 0 carries the initial pore pressure; the heat/water set then
    // follows the settled positions
    loading_steps = prepare_coupled_initial_state(m);
    // the stage's compaction is not a source of the pore water at t = 0
    std::fill(F.ev_acc.begin(), F.ev_acc.end(), 0.0);
    if (loading_steps > 0) {
      sync_positions(m, mirrors);
      rebuild_geometry(m);
      H.properties();
      if (W) W->update_state(P.T, H.Sr);
    }
    if (W) W->mass0 = W->water_mass(H.Sr);
    ls.x_geom = P.x;
    ls.V_geom = P.V;
    ls.S = cs.scale_max;
    ls.next_checkpoint = cs.checkpoint_interval > 0.0 ? cs.checkpoint_interval : INFINITY;
  }
  if (thermal) {
    // particles beyond the real ones (walls, load and driven particles) keep T0
    F.T_n.assign(Nm, kZeroCelsius + s.T0_C);
    F.T_np1 = F.T_n;
  }
  // implicit water: the solid feels its undrained pore stiffness from t = 0 (not in the gravity
  // stage above, which holds pl)
  if (undrained) mech.set_pore_modulus(pore_modulus_bound(s));
  const std::size_t fprobe = cs.failure ? probe_particle(m, cs.failure->probe) : 0;
  if (o.restart.empty() && cs.failure) ls.u_prev[0] = F.u[0][fprobe], ls.u_prev[1] = F.u[1][fprobe];
  S_history.emplace_back(ls.t, ls.S);
  double t_heat = 0.0, t_water = 0.0, t_mech = 0.0, t_geom = 0.0, t_ckpt = 0.0;
  double S_min = INFINITY, S_max = 0.0;
  std::size_t k = 0;
  while (k < times.size() && times[k] <= ls.t * (1.0 + 1e-14)) ++k;  // restart: events passed
  res.steps = ls.steps;
  while (k < times.size()) {
    const double dtm_cfl = cs.dt_m > 0.0 ? cs.dt_m : mech.stable_dt();
    double dt = qs ? cs.dt_h_max : std::min(cs.dt_h_max, ls.S * cs.mech_steps * dtm_cfl);
    auto c0 = Clock::now();
    if (thermal && implicit_heat) {
      dt = implicit_heat_cap(m, r, dt);  // no stability limit; the scene's cap, if any
    } else if (thermal) {
      H.rate(r);
      ++res.rhs_evals;
      const StepLimits L = step_limits(m);
      dt = cap_temperature_change(m, r, L.max_dT_K, std::min(dt, L.dt));
    }
    if (wint == "explicit") dt = std::min(dt, W->explicit_limit(m.h));
    if (W && s.hydraulic->dt_max > 0.0) dt = std::min(dt, s.hydraulic->dt_max);
    bool land = false;
    if (ls.t + dt >= times[k] - 1e-12 * times[k]) {
      dt = times[k] - ls.t;
      land = true;
    }
    // heat: backward Euler in the enthalpy form, or explicit Euler in the apparent-capacity form
    for (std::size_t i = 0; i < n; ++i) T_old[i] = P.T[i];
    if (thermal) {
      Sr_old = H.Sr;
      if (W) frozen_old = W->frozen;
      if (implicit_heat) {
        implicit_heat_advance(P, m.nbr, m.geom, H, dt, heat_opt, m.heat_implicit);
      } else {
        for (std::size_t i = 0; i < n; ++i)
          if (!P.fixed_T[i]) P.T[i] += dt * r[i] / H.C_app[i];
        H.properties();
      }
      if (W) {
        W->update_state(P.T, H.Sr);
        W->set_phase_change(Sr_old, H.Sr, frozen_old, dt);
      }
    }
    t_heat += seconds_since(c0);
    if (undrained) {
      W->begin_undrained(und);
      for (std::size_t i = 0; i < n; ++i) F.pl[i] = W->pl[i];  // ponding may have changed pl
      mech.copy_partner_stress();
    }
    c0 = Clock::now();
    if (qs) {
      // quasi-static: relax to equilibrium at the macro step's end temperatures
      mech.begin_relaxation(qs->eta, qs->alpha);
      long j = 0;
      bool settled = false;
      // the whole temperature change in the first step, none after it
      if (thermal)
        for (std::size_t i = 0; i < n; ++i) F.T_n[i] = T_old[i], F.T_np1[i] = P.T[i];
      for (; j < qs->max_steps; ++j) {
        mech.step(dtm_cfl);
        if (thermal && j == 0) std::copy(P.T.begin(), P.T.begin() + std::int64_t(n), F.T_n.begin());
        if (j + 1 >= qs->min_steps && mech.max_speed() < qs->v_tol) {
          settled = true;
          ++j;
          break;
        }
      }
      mech.end_relaxation();
      ls.mech_steps += j;
      ls.qs_steps_max = std::max(ls.qs_steps_max, j);
      if (!settled) {
        ++ls.qs_unsettled;
        if (std::isnan(ls.qs_first_unsettled_t)) ls.qs_first_unsettled_t = ls.t + dt;
      }
    }
    // mechanics: N_m steps of dt_m (time scaling S > 1), or real time at the CFL step
    int nsub = qs ? 0 : cs.mech_steps;
    double dtm = dtm_cfl;
    if (!qs && dt <= nsub * dtm_cfl) {
      nsub = std::max(1, int(std::ceil(dt / dtm_cfl - 1e-9)));
      dtm = dt / nsub;
    }
    if (!qs) {
      const double S = dt / (nsub * dtm);
      S_min = std::min(S_min, S);
      S_max = std::max(S_max, S);
    }
    for (int j = 0; j < nsub; ++j) {
      if (thermal) {
        const double f0 = double(j) / nsub, f1 = double(j + 1) / nsub;
        for (std::size_t i = 0; i < n; ++i) {
          F.T_n[i] = T_old[i] + f0 * (P.T[i] - T_old[i]);
          F.T_np1[i] = T_old[i] + f1 * (P.T[i] - T_old[i]);
        }
      }
      mech.step(dtm);
    }
    ls.mech_steps += nsub;
    t_mech += seconds_since(c0);
    // pore water with the solid's volume change over the macro step (physical clock)
    c0 = Clock::now();
    if (W) {
      for (std::size_t i = 0; i < n; ++i) div[i] = undrained ? 0.0 : F.ev_acc[i] / dt;
      if (undrained) W->end_undrained(F.pl);  // the flow starts from the undrained pressures
      if (wint == "tpi")
        W->tpi_step(dt);
      else if (wint == "implicit")
        W->implicit_step(dt);
      else
        W->explicit_step(dt);
      if (s.hydraulic->shepard_every > 0 && (ls.steps + 1) % s.hydraulic->shepard_every == 0)
        W->shepard();
      for (std::size_t i = 0; i < n; ++i) F.pl[i] = W->pl[i];
      mech.copy_partner_stress();
    }
    std::fill(F.ev_acc.begin(), F.ev_acc.end(), 0.0);
    t_water += seconds_since(c0);
    // geometry of the heat and water kernels
    c0 = Clock::now();
    sync_positions(m, mirrors);
    double moved2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double ex = P.x[0][i] - ls.x_geom[0][i], ey = P.x[1][i] - ls.x_geom[1][i];
      moved2 = std::max(moved2, ex * ex + ey * ey);
    }
    if (moved2 > std::pow(cs.geometry_refresh_over_dx * s.dx, 2)) {
      rebuild_geometry(m);
      ls.x_geom = P.x;
      ls.V_geom = P.V;
      ++ls.rebuilds;
    }
    t_geom += seconds_since(c0);
    ++ls.steps;
    res.steps = ls.steps;
    ls.t = land ? times[k] : ls.t + dt;
    check_state(m, ls.t, cs.runaway_velocity);
    // the time scaling follows the kinetic energy of the mechanics
    if (!qs && cs.adaptive.v_rms > 0.0) {
      double e2 = 0.0, mass = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        e2 += F.m[i] * (F.v[0][i] * F.v[0][i] + F.v[1][i] * F.v[1][i]);
        mass += F.m[i];
      }
      const double v_rms = std::sqrt(e2 / mass);
      const double S_old = ls.S;
      if (v_rms > cs.adaptive.v_rms) {
        ls.S = std::max(cs.scale_min, 0.5 * ls.S);
        ls.quiet = 0;
      } else if (v_rms < 0.25 * cs.adaptive.v_rms && ++ls.quiet >= cs.adaptive.quiet_steps) {
        ls.S = std::min(cs.scale_max, cs.adaptive.grow * ls.S);
        ls.quiet = 0;
      }
      if (ls.S != S_old) S_history.emplace_back(ls.t, ls.S);
    }
    // failure and arrest from the probe's displacement rate on the physical clock
    if (cs.failure) {
      const double du = std::hypot(F.u[0][fprobe] - ls.u_prev[0], F.u[1][fprobe] - ls.u_prev[1]);
      const double rate = du / dt;
      ls.u_prev[0] = F.u[0][fprobe], ls.u_prev[1] = F.u[1][fprobe];
      ls.rate_max = std::max(ls.rate_max, rate);
      if (std::isnan(ls.failure_t) && rate > cs.failure->rate) ls.failure_t = ls.t;
      if (!std::isnan(ls.failure_t) && std::isnan(ls.arrest_t) && rate < cs.failure->arrest_rate)
        ls.arrest_t = ls.t;
    }
    if (!o.out_dir.empty() && ls.t >= ls.next_checkpoint * (1.0 - 1e-12)) {
      c0 = Clock::now();
      const std::filesystem::path dir = std::filesystem::path(o.out_dir) / "checkpoints";
      std::filesystem::create_directories(dir);
      while (ls.next_checkpoint <= ls.t * (1.0 + 1e-12))
        ls.next_checkpoint += cs.checkpoint_interval;
      save_checkpoint(m, ls, (dir / checkpoint_name(ls.t)).string());
      t_ckpt += seconds_since(c0);
    }
    fire_events(ls.t, res.steps, times, k, on_event, progress);
  }
  res.sim_time = ls.t;
  if (W) W->wall_s += t_water;
  CoupledStats& st = res.coupled;
  st.loading_steps = loading_steps;
  st.restarted_from = o.restart;
  st.mech_steps = ls.mech_steps;
  st.S_min = S_min, st.S_max = S_max;
  st.S_history = S_history;
  st.rebuilds = ls.rebuilds;
  st.t_heat = t_heat, st.t_water = t_water, st.t_mech = t_mech, st.t_geom = t_geom;
  st.t_ckpt = t_ckpt;
  st.qs_unsettled = ls.qs_unsettled, st.qs_steps_max = ls.qs_steps_max;
  st.qs_first_unsettled_t = ls.qs_first_unsettled_t;
  st.failure_t = ls.failure_t, st.arrest_t = ls.arrest_t, st.rate_max = ls.rate_max;
}

}  // namespace casmf::sph
