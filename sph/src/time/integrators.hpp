// The time loops (internal to casmf_sph): they advance the model through the event times,
// calling on_event at each one.
#pragma once
#include <functional>
#include <vector>

#include "casmf/sph/implicit_heat.hpp"
#include "casmf/sph/simulation.hpp"

namespace casmf::sph {

using EventFn = std::function<void(std::size_t, double)>;
using ProgressFn = std::function<void(double, long)>;

// Fires every event whose time the clock t has reached (k: the next event) and reports progress.
inline void fire_events(double t, long steps, const std::vector<double>& times, std::size_t& k,
                        const EventFn& on_event, const ProgressFn& progress) {
  while (k < times.size() && t >= times[k] * (1.0 - 1e-14)) {
    on_event(k, times[k]);
    ++k;
  }
  progress(t, steps);
}

// The scene's time loop through the event times.
void run_time_loop(Model& m, const std::vector<double>& times, const EventFn& on_event,
                   const ProgressFn& progress, RunResult& res, const RunOptions& o);

void run_explicit(Model& m, const std::vector<double>& times, const EventFn& on_event,
                  const ProgressFn& progress, RunResult& res);
// Rigid thermal-hydraulic scenes: explicit heat, then pore water (explicit or TPI) per step.
void run_rigid_thm(Model& m, const std::vector<double>& times, const EventFn& on_event,
                   const ProgressFn& progress, RunResult& res);
// Coupled scenes: the state before t = 0 (gravity loading; returns its mechanical steps), and
// the double-scale loop (coupling.hpp).
long prepare_coupled_initial_state(Model& m);
void run_coupled(Model& m, const std::vector<double>& times, const EventFn& on_event,
                 const ProgressFn& progress, RunResult& res, const RunOptions& o);
// Thermal-only scenes with the backward-Euler heat step (implicit_heat.hpp).
void run_implicit_heat(Model& m, const std::vector<double>& times, const EventFn& on_event,
                       const ProgressFn& progress, RunResult& res);
// The implicit heat step's options from the scene.
ImplicitHeatOptions implicit_heat_options(const Scene& s);
void run_cvode(Model& m, const std::vector<double>& times, const EventFn& on_event,
               const ProgressFn& progress, RunResult& res);

}  // namespace casmf::sph
