// The run of a mechanical scene: leap-frog steps at the solid CFL step to the end time, probes,
// VTU files and summary.json (mechanics.hpp).
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/simulation.hpp"
#include "output/outputs.hpp"

namespace casmf::sph {

namespace {

void write_file(const std::string& dir, const std::string& name, const std::string& text) {
  const std::filesystem::path p = std::filesystem::path(dir) / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream f(p);
  f << text;
}

std::string vtu_text(const Model& m, const Mechanics& mech) {
  const auto& P = m.P();
  const MechFields& F = mech.fields();
  const std::size_t N = P.size();
  std::ostringstream o;
  o.precision(10);
  vtu_header(o, N);
  auto field = [&](const char* name, auto&& f) {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < N; ++i) o << f(i) << "\n";
    o << "</DataArray>\n";
  };
  field("ux", [&](std::size_t i) { return F.u[0][i]; });
  field("uy", [&](std::size_t i) { return F.u[1][i]; });
  field("vx", [&](std::size_t i) { return F.v[0][i]; });
  field("vy", [&](std::size_t i) { return F.v[1][i]; });
  field("p_star", [&](std::size_t i) { return mech.p_star(i); });
  field("q", [&](std::size_t i) { return mech.q(i); });
  field("eq_p", [&](std::size_t i) { return F.state[i].eq_p; });
  field("sxy", [&](std::size_t i) { return F.state[i].sig[3]; });
  field("mode", [&](std::size_t i) { return int(F.mode[i]); });
  o << "</PointData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  vtu_points_and_cells(o, P.x[0], P.x[1], N);
  return o.str();
}

// Probes follow the particle nearest to their point at t = 0 (free particles only).
std::vector<std::size_t> probe_particles(const Model& m, const Mechanics& mech) {
  const Scene& s = m.scene;
  const auto& P = m.P();
  std::vector<std::size_t> probe_i;
  for (const ProbeSpec& p : s.probes) {
    double best = INFINITY;
    std::size_t bi = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (mech.fields().mode[i] != MechMode::free) continue;
      const double d = std::hypot(P.x[0][i] - p.at[0], P.x[1][i] - p.at[1]);
      if (d < best) best = d, bi = i;
    }
    probe_i.push_back(bi);
  }
  return probe_i;
}

// probes.csv, particles.pvd and summary.json of a mechanical run.
void write_outputs(const Model& m, const MechRunResult& res, const std::string& out_dir,
                   const std::string& probes,
                   const std::vector<std::pair<double, std::string>>& vtus, double dt_cfl) {
  const Scene& s = m.scene;
  const auto& P = m.P();
  write_file(out_dir, "probes.csv", probes);
  std::ostringstream pvd;
  pvd.precision(12);
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
         "<Collection>\n";
  for (const auto& [time, file] : vtus)
    pvd << "<DataSet timestep=\"" << time << "\" part=\"0\" file=\"" << file << "\"/>\n";
  pvd << "</Collection>\n</VTKFile>\n";
  if (!vtus.empty()) write_file(out_dir, "particles.pvd", pvd.str());
  nlohmann::json j;
  j["scene"] = s.name;
  j["physics"] = "mechanical";
  j["particles"] = P.size();
  j["steps"] = res.steps;
  j["gravity_loading_steps"] = res.loading_steps;
  j["dt_cfl_initial_s"] = dt_cfl;
  j["wall_s"] = res.wall_s;
  j["threads"] = omp_get_max_threads();
  j["neighbour_rebuilds"] = res.timers.rebuilds;
  j["time_s"] = {{"neighbours", res.timers.neighbours},
                 {"velocity_gradient", res.timers.gradient},
                 {"constitutive", res.timers.constitutive},
                 {"momentum", res.timers.momentum},
                 {"update", res.timers.update}};
  j["pore_pressure"] = "not joined: sigma = sigma* (pl = 0)";
  write_file(out_dir, "summary.json", j.dump(2) + "\n");
}

}  // namespace

MechRunResult run_mechanical(Model& m, const std::string& out_dir, bool progress) {
  const Scene& s = m.scene;
  Mechanics mech(m);
  const auto& P = m.P();
  const std::vector<std::size_t> probe_i = probe_particles(m, mech);
  MechRunResult res;
  if (s.mechanical->gravity_loading) res.loading_steps = mech.gravity_loading();
  std::ostringstream probes;
  probes.precision(12);
  probes << "t_s,probe,ux_m,uy_m,vx_m_per_s,vy_m_per_s,p_star_Pa,q_Pa,eq_p,sxx_Pa,syy_Pa,szz_Pa,"
            "sxy_Pa,status\n";  // docs/sph-scenes.md, the output convention
  auto record = [&](double t) {
    const MechFields& F = mech.fields();
    for (std::size_t k = 0; k < probe_i.size(); ++k) {
      const std::size_t i = probe_i[k];
      const Vec6& sg = F.state[i].sig;
      probes << t << "," << s.probes[k].name << "," << F.u[0][i] << "," << F.u[1][i] << ","
             << F.v[0][i] << "," << F.v[1][i] << "," << mech.p_star(i) << "," << mech.q(i) << ","
             << F.state[i].eq_p << "," << sg[0] << "," << sg[1] << "," << sg[2] << "," << sg[3]
             << "," << status_name(Status(F.status[i])) << "\n";
      res.probe_rows.push_back({t, k, mech.p_star(i), mech.q(i), sg[3]});
    }
  };
  std::vector<std::pair<double, std::string>> vtus;
  auto vtu = [&](double t) {
    if (out_dir.empty() || s.vtu_interval_s < 0.0) return;
    char name[64];
    std::snprintf(name, sizeof name, "particles/step_%05zu.vtu", vtus.size());
    write_file(out_dir, name, vtu_text(m, mech));
    vtus.emplace_back(t, name);
  };
  record(0.0);
  vtu(0.0);
  const double dt_cfl = mech.stable_dt();
  const double probe_dt = s.probe_interval_s > 0 ? s.probe_interval_s : s.end_s / 100.0;
  double t = 0.0, next_probe = probe_dt;
  std::size_t next_out = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  while (t < s.end_s * (1.0 - 1e-12)) {
    double dt = std::min(mech.stable_dt(), s.end_s - t);
    // land on probe times within a step
    if (next_probe - t < dt * (1.0 + 1e-9)) dt = next_probe - t;
    if (next_out < s.output_times.size() && s.output_times[next_out] - t < dt * (1.0 + 1e-9))
      dt = s.output_times[next_out] - t;
    if (dt <= 0.0) dt = std::min(mech.stable_dt(), s.end_s - t);
    mech.step(dt);
    t += dt;
    ++res.steps;
    if (t >= next_probe * (1.0 - 1e-9)) {
      record(t);
      next_probe += probe_dt;
    }
    while (next_out < s.output_times.size() && t >= s.output_times[next_out] * (1.0 - 1e-9)) {
      vtu(t);
      ++next_out;
    }
    const auto now = std::chrono::steady_clock::now();
    if (progress && std::chrono::duration<double>(now - last).count() > 2.0) {
      std::fprintf(stderr, "\rt = %.4g / %.4g s, %ld steps", t, s.end_s, res.steps);
      last = now;
    }
  }
  if (progress) std::fprintf(stderr, "\n");
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.sim_time = t;
  res.timers = mech.timers();
  res.particles = P.size();
  if (!out_dir.empty()) write_outputs(m, res, out_dir, probes.str(), vtus, dt_cfl);
  return res;
}

}  // namespace casmf::sph
