// The time loop's stages (internal to casmf_sph; docs/sph-map.md, "one macro step"). A macro
// step of dt, chosen by the step planner, runs the scene's list of stages in order, advances
// the clock, runs the end-of-step stages (monitors, checkpoint) and fires the events it
// reached. The list is chosen from the scene once, by make_stages.
#pragma once
#include <memory>
#include <vector>

#include "casmf/sph/simulation.hpp"
#include "time/coupled_state.hpp"

namespace casmf::sph {

// What the stages of one run share: the model, the run's options and result, the event times,
// the loop state (the clock, the step count, the time scaling; a checkpoint holds it) and this
// macro step.
struct LoopContext {
  LoopContext(Model& model, const RunOptions& opts, RunResult& result,
              const std::vector<double>& event_times)
      : m(model), o(opts), res(result), times(event_times) {}
  Model& m;
  const RunOptions& o;
  RunResult& res;
  const std::vector<double>& times;
  LoopState ls;
  std::vector<double> r;   // the heat rate at the step's start (when the planner needs it)
  double dt = 0.0;         // this macro step (after landing on the next event)
  double dt_m = 0.0;       // its mechanical step (planner)
  double t_next = 0.0;     // the clock at its end (the event time exactly when it lands)
  long step = 0;           // its number, 1, 2, ...
  long solver_steps = -1;  // a stage with its own steps (CVODE) reports their count here
};

// One stage of the macro step. start and finish run once per run (in list order), begin_step
// before any stage of a step advances (the state at the step's start), advance is the stage's
// part of the step. clock, when set, accumulates the stage's wall time (summary.json).
class Stage {
 public:
  virtual ~Stage() = default;
  virtual void start(LoopContext&) {}
  virtual void begin_step(LoopContext&) {}
  virtual void advance(LoopContext&) = 0;
  virtual void finish(LoopContext&) {}
  double* clock = nullptr;
};
using StagePtr = std::unique_ptr<Stage>;

class SolidLink;  // the coupled scenes' link between the solid and the heat/water set

// The scene's stages: `step` advance the state over the macro step, `after` run at its end
// with the clock advanced.
struct StageList {
  std::unique_ptr<SolidLink> solid;  // coupled scenes
  std::vector<StagePtr> step, after;
  StageList();
  ~StageList();
  StageList(StageList&&) noexcept;
};
StageList make_stages(LoopContext& c);

// Heat (thermal/heat_stages.cpp, thermal/cvode_heat.cpp).
StagePtr explicit_heat_stage(Model& m);        // thermal-only: Euler or SSP-RK3, T or enthalpy
StagePtr euler_heat_stage();                   // explicit Euler, apparent capacity (THM scenes)
StagePtr backward_euler_heat_stage(Model& m);  // implicit_heat_advance
StagePtr cvode_heat_stage();                   // CVODE to the step's end (the next event)
StagePtr with_heat_to_water(StagePtr heat);    // then the water's state and phase-change source

// Pore water (hydraulic/water_stage.cpp): one step by the scene's integrator and the Shepard
// filter; with the solid, its volume change as the source and pl back to it.
StagePtr water_stage(SolidLink* solid);

// The solid of coupled scenes (time/coupled_stages.cpp).
StagePtr undrained_begin_stage(SolidLink& solid);
StagePtr relaxation_stage(SolidLink& solid);
StagePtr substeps_stage(SolidLink& solid);
StagePtr geometry_stage(SolidLink& solid);
StagePtr monitors_stage(SolidLink& solid);
StagePtr checkpoint_stage();

}  // namespace casmf::sph
