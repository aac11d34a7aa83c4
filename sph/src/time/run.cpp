// sph::run: the event times of a scene, the outputs and monitors at each, the progress line,
// the time loop of the scene's kind, and summary.json (docs/sph-map.md).
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "casmf/io/output.hpp"
#include "output/outputs.hpp"
#include "output/summary.hpp"
#include "time/integrators.hpp"

namespace casmf::sph {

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

// The progress line on stderr: rates and ETA from the first report on, so that a restarted run
// counts its own work only.
class Progress {
 public:
  Progress(const Model& m, bool on) : m_(m), on_(on) {}
  void operator()(double t, long steps) {
    if (!on_) return;
    const auto now = Clock::now();
    if (t_first_ < 0.0) {
      t_first_ = t;
      steps_first_ = steps;
      tp0_ = now;
      return;
    }
    const double el = std::chrono::duration<double>(now - tp0_).count();
    if (el < 3.0 || std::chrono::duration<double>(now - last_).count() < 2.0) return;
    last_ = now;
    const Scene& s = m_.scene;
    const double eta = t > t_first_ ? el * (s.end_s - t) / (t - t_first_) : 0.0;
    const bool hours = s.end_s > 7200.0;  // long runs report simulated hours
    // the rate on the simulated clock: wall seconds per simulated hour (or second)
    const double per = t > t_first_ ? el / ((t - t_first_) / (hours ? 3600.0 : 1.0)) : 0.0;
    std::fprintf(stderr,
                 "\rsph %s: t = %.4g / %.4g %s, %ld steps, %.3g s wall per simulated %s, %.3g "
                 "particle-steps/s, ETA %.0f s   ",
                 s.name.c_str(), hours ? t / 3600.0 : t, hours ? s.end_s / 3600.0 : s.end_s,
                 hours ? "h" : "s", steps, per, hours ? "h" : "s",
                 double(steps - steps_first_) * m_.P().n_real / el, eta);
  }

 private:
  const Model& m_;
  bool on_;
  double t_first_ = -1.0;
  long steps_first_ = 0;
  Clock::time_point tp0_ = Clock::now(), last_ = Clock::now();
};

void write_summary(const Model& m, RunResult& res, const RunOptions& o, const Provenance& prov) {
  res.summary = summary_json(m, res, prov.finish());
  if (!o.out_dir.empty())
    write_file_atomic((std::filesystem::path(o.out_dir) / "summary.json").string(), res.summary);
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
  m.heat->properties();
  res.energy_initial = total_enthalpy(m);
  if (o.restart.empty()) {  // a restarted run writes from its restart time on
    out.profiles(0.0);
    out.probes(0.0);
    out.vtu(0.0);
    for (RunMonitor* mon : o.monitors) mon->start(m);
  }
  const auto t0 = Clock::now();
  double t_out = 0.0;  // wall time in the output writers (summary.json: output_wall_s)
  auto timed = [&](auto&& write) {
    const auto c0 = Clock::now();
    write();
    t_out += std::chrono::duration<double>(Clock::now() - c0).count();
  };
  auto on_event = [&](std::size_t k, double t) {
    const int f = ev.flags[k];
    if (f & 1) {
      timed([&] { out.profiles(t); });
      for (RunMonitor* mon : o.monitors) mon->output(m, t);
    }
    if (f & 2) {
      timed([&] { out.probes(t); });
      for (RunMonitor* mon : o.monitors) mon->probes(m, t);
    }
    if (f & 5) timed([&] { out.vtu(t); });
  };
  Progress progress(m, o.progress);
  const ProgressFn pf = [&](double t, long steps) { progress(t, steps); };
  run_time_loop(m, ev.times, on_event, pf, res, o);
  timed([&] { out.finish(); });
  res.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (o.progress && res.wall_s > 3.0) std::fprintf(stderr, "\n");
  res.energy_final = total_enthalpy(m);
  for (RunMonitor* mon : o.monitors) mon->finish(m, res, o.out_dir);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", t_out);
  res.summary_sections.emplace_back("/output_wall_s", buf);
  write_summary(m, res, o, prov);
  return res;
}

}  // namespace casmf::sph
