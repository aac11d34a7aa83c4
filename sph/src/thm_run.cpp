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

#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"
#include "integrators.hpp"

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
}

void run_coupled(Model& m, const std::vector<double>& times, const EventFn& on_event,
                 const ProgressFn& progress, RunResult& res) {
  Particles<2>& P = m.P();
  const Scene& s = m.scene;
  const CouplingSpec& cs = *s.coupling;
  Mechanics& mech = *m.mech;
  MechFields& F = mech.fields();
  HeatKernel<2>& H = *m.heat;
  HydraulicKernel* W = m.hydro.get();
  const std::size_t n = P.n_real, Nm = F.mode.size();
  const bool thermal = s.thermal, tpi = W && s.hydraulic->integrator == "tpi";
  const MirrorMap mirrors = mirror_map(P, s.dx);
  std::vector<double> r, Sr_old, T_old(P.T.begin(), P.T.begin() + n), div(n, 0.0);
  std::vector<std::uint8_t> frozen_old;
  std::array<std::vector<double>, 2> x_geom = {
      std::vector<double>(P.x[0].begin(), P.x[0].begin() + n),
      std::vector<double>(P.x[1].begin(), P.x[1].begin() + n)};

  H.properties();
  if (W) {
    W->update_state(P.T, H.Sr);
    W->mass0 = W->water_mass(H.Sr);
    W->div_vs = div.data();
    for (std::size_t i = 0; i < n; ++i) F.pl[i] = W->pl[i];
    mech.copy_partner_stress();
  }
  const long loading_steps = prepare_coupled_initial_state(m);
  if (thermal) {
    // particles beyond the real ones (walls, load and driven particles) keep T0
    F.T_n.assign(Nm, kZeroCelsius + s.T0_C);
    F.T_np1 = F.T_n;
  }
  double t_heat = 0.0, t_water = 0.0, t_mech = 0.0, t_geom = 0.0;
  double S_min = INFINITY, S_max = 0.0;
  long mech_steps = 0, rebuilds = 0;
  double t = 0.0;
  std::size_t k = 0;
  while (k < times.size()) {
    const double dtm_cfl = cs.dt_m > 0.0 ? cs.dt_m : mech.stable_dt();
    double dt = std::min(cs.dt_h_max, cs.scale_max * cs.mech_steps * dtm_cfl);
    auto c0 = Clock::now();
    if (thermal) {
      H.rate(r);
      ++res.rhs_evals;
      const StepLimits L = step_limits(m);
      dt = std::min(dt, L.dt);
      if (std::isfinite(L.max_dT_K)) {
        double rmax = 0.0;
        for (std::size_t i = 0; i < n; ++i)
          if (!P.fixed_T[i]) rmax = std::max(rmax, std::abs(r[i]) / H.C_app[i]);
        if (rmax > 0.0) dt = std::min(dt, L.max_dT_K / rmax);
      }
    }
    if (W && !tpi) dt = std::min(dt, W->explicit_limit(m.h));
    if (W && s.hydraulic->dt_max > 0.0) dt = std::min(dt, s.hydraulic->dt_max);
    bool land = false;
    if (t + dt >= times[k] - 1e-12 * times[k]) {
      dt = times[k] - t;
      land = true;
    }
    // heat: explicit Euler in the apparent-capacity form
    for (std::size_t i = 0; i < n; ++i) T_old[i] = P.T[i];
    if (thermal) {
      Sr_old = H.Sr;
      if (W) frozen_old = W->frozen;
      for (std::size_t i = 0; i < n; ++i)
        if (!P.fixed_T[i]) P.T[i] += dt * r[i] / H.C_app[i];
      H.properties();
      if (W) {
        W->update_state(P.T, H.Sr);
        W->set_phase_change(Sr_old, H.Sr, frozen_old, dt);
      }
    }
    t_heat += seconds_since(c0);
    // mechanics: N_m steps of dt_m (time scaling S > 1), or real time at the CFL step
    c0 = Clock::now();
    int nsub = cs.mech_steps;
    double dtm = dtm_cfl;
    if (dt <= nsub * dtm_cfl) {
      nsub = std::max(1, int(std::ceil(dt / dtm_cfl - 1e-9)));
      dtm = dt / nsub;
    }
    const double S = dt / (nsub * dtm);
    S_min = std::min(S_min, S);
    S_max = std::max(S_max, S);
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
    mech_steps += nsub;
    t_mech += seconds_since(c0);
    // pore water with the solid's volume change over the macro step (physical clock)
    c0 = Clock::now();
    if (W) {
      for (std::size_t i = 0; i < n; ++i) div[i] = F.ev_acc[i] / dt;
      if (tpi)
        W->tpi_step(dt);
      else
        W->explicit_step(dt);
      if (s.hydraulic->shepard_every > 0 && (res.steps + 1) % s.hydraulic->shepard_every == 0)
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
      const double ex = P.x[0][i] - x_geom[0][i], ey = P.x[1][i] - x_geom[1][i];
      moved2 = std::max(moved2, ex * ex + ey * ey);
    }
    if (moved2 > std::pow(cs.geometry_refresh_over_dx * s.dx, 2)) {
      rebuild_geometry(m);
      for (int c = 0; c < 2; ++c) std::copy(P.x[c].begin(), P.x[c].begin() + n, x_geom[c].begin());
      ++rebuilds;
    }
    t_geom += seconds_since(c0);
    ++res.steps;
    t = land ? times[k] : t + dt;
    fire_events(t, res.steps, times, k, on_event, progress);
  }
  res.sim_time = t;
  if (W) W->wall_s += t_water;
  const MechTimers& mt = mech.timers();
  res.coupled = {{"macro_steps", res.steps},
                 {"gravity_loading_steps", loading_steps},
                 {"mechanical_steps", mech_steps},
                 {"time_scaling", {{"min", S_min}, {"max", S_max}}},
                 {"dt_m_cfl_s", mech.stable_dt()},
                 {"geometry_rebuilds", rebuilds},
                 {"particles", {{"real", n}, {"solid_total", Nm}}},
                 {"time_s",
                  {{"heat", t_heat},
                   {"water", t_water},
                   {"mechanics", t_mech},
                   {"geometry", t_geom},
                   {"mechanics_split",
                    {{"neighbours", mt.neighbours},
                     {"velocity_gradient", mt.gradient},
                     {"constitutive", mt.constitutive},
                     {"momentum", mt.momentum},
                     {"update", mt.update}}}}}};
}

}  // namespace casmf::sph
