// The time loop (internal to casmf_sph, time_loop.cpp): it advances the model through the event
// times, calling on_event at each one.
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

// Coupled scenes: the state before t = 0 (gravity loading; returns its mechanical steps).
long prepare_coupled_initial_state(Model& m);
// The implicit heat step's options from the scene.
ImplicitHeatOptions implicit_heat_options(const Scene& s);

}  // namespace casmf::sph
