// Coupled thermo-hydro-mechanical scenes: the solid particle set, the loop state and its
// checkpoints, and the loop's monitors (coupling.hpp; the loop is time_loop.cpp, its coupled
// stages coupled_stages.cpp). The heat and pore-water kernels run on the model's particles (real
// particles plus their mirrors); the mechanics runs on its own set (the same real particles, in
// the same order, plus walls and load particles). After every macro step the real positions and
// volumes are copied across and the mirrors reflected again; the neighbour list and pair geometry
// of the heat and water kernels are rebuilt once particles have moved a fraction of dx.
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
#include "time/coupled_state.hpp"

namespace casmf::sph {

// A mirror's position is its source reflected across one or two axis-aligned planes, found
// from the positions at build time.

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

// The pore water's largest stiffness on the solid, Kl / n of the least porous material: the
// stress carries Sr pl, and Sr f / C = (Sr + eta (1 - Sr)) Kl / n <= Kl / n (Cs_u only lowers
// it), so no state stiffens the solid beyond this.
double pore_modulus_bound(const Scene& sc) {
  double n_min = 1.0;
  for (const HeatMaterial& hm : sc.materials)
    if (hm.porosity > 0.0) n_min = std::min(n_min, hm.porosity);
  return sc.hydraulic && sc.hydraulic->Kl > 0.0 ? sc.hydraulic->Kl / n_min : 0.0;
}

void build_coupled(Model& m) {
  const Particles<2>& P = m.P();
  auto s = std::make_unique<Model>();
  s->scene = m.scene;
  s->h = m.h;
  s->kernel = m.kernel;
  Particles<2>& Q = s->built.P;
  Q.allocate_thermal();
  Q.period_x = P.period_x, Q.period_x0 = P.period_x0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    Q.add(P.pos(i), P.V[i], Kind::real, -1, P.material[i]);
    Q.T[i] = P.T[i];
  }
  Q.n_real = P.n_real;
  m.solid = std::move(s);
  m.mech = std::make_unique<Mechanics>(*m.solid);
  // explicit water holds pl through the solid steps but its waves are undrained all the same
  const Scene& sc = m.scene;
  if (sc.hydraulic && sc.hydraulic->integrator == WaterIntegrator::explicit_step)
    m.mech->set_pore_modulus(pore_modulus_bound(sc));
}

namespace {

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

}  // namespace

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
  w.add("loop.quasi_static_converging",
        std::vector<double>{double(ls.qs_converging), ls.qs_first_converging_t});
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
  if (r.has("loop.quasi_static_converging")) {  // absent before the ke_decay option
    r.get("loop.quasi_static_converging", f, 2);
    ls.qs_converging = long(f[0]), ls.qs_first_converging_t = f[1];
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

}  // namespace casmf::sph
