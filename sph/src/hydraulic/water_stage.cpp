// The pore-water stage of the time loop (docs/sph-model.md sections 6 and 11.4): one step by
// the scene's integrator and the Shepard filter at its interval; with the solid of a coupled
// scene, the solid's volume change over the macro step as the source (none in the undrained
// split, whose flow starts from the undrained pressures) and pl back to the solid; with
// thermal.advection "darcy", the Darcy flux of the new pressures for the next heat step.
#include <algorithm>

#include "time/solid_link.hpp"
#include "time/stage.hpp"
#include "time/steps.hpp"

namespace casmf::sph {

namespace {

class Water final : public Stage {
 public:
  explicit Water(SolidLink* solid) : l_(solid) {}
  // the flux of the state the loop starts from (a restart's pressures)
  void start(LoopContext& c) override {
    darcy_ = c.m.scene.advection_flux == Scene::AdvectionFlux::darcy;
    if (darcy_) c.m.hydro->darcy_flux();
  }
  void advance(LoopContext& c) override {
    HydraulicKernel& W = *c.m.hydro;
    const HydraulicSpec& hs = *c.m.scene.hydraulic;
    if (l_) {
      for (std::size_t i = 0; i < c.m.P().n_real; ++i)
        l_->div[i] = l_->undrained || l_->fixed_stress ? 0.0 : l_->F.ev_acc[i] / c.dt;
      if (l_->undrained) W.end_undrained(l_->F.pl);
    }
    water_step(c.m, c.dt);
    if (hs.shepard_every > 0 && c.step % hs.shepard_every == 0) W.shepard();
    if (darcy_) W.darcy_flux();  // carries the heat of the next step
    if (l_) {
      l_->pl_to_solid();
      std::fill(l_->F.ev_acc.begin(), l_->F.ev_acc.end(), 0.0);
    }
  }

 private:
  SolidLink* l_;
  bool darcy_ = false;
};

}  // namespace

StagePtr water_stage(SolidLink* solid) {
  return std::make_unique<Water>(solid);
}

}  // namespace casmf::sph
