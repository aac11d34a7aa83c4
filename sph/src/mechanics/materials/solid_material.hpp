// The solid's constitutive laws behind one small interface (internal to casmf_sph;
// docs/sph-model.md section 8): one class per law in its own file, created from the parsed
// material by make_solid_material (registry.cpp). A new law is one new file and one line there.
#pragma once
#include <memory>
#include <string>

#include "casmf/integrate.hpp"
#include "casmf/sph/mechanics.hpp"

namespace casmf::sph {

// One particle's step: the strain increment and either the temperatures of the step (thermal
// scenes: the law owns the suction and the thermal strain) or the prescribed suction.
struct SolidStepIn {
  Vec6 deps = Vec6::Zero();
  bool thermal = false;
  double T_n = 0.0, T_np1 = 0.0;  // K
  double si = 0.0;                // Pa, when not thermal
  bool tangent = false;           // the wave modulus is wanted (CFL refresh)
  bool elastic_only = false;      // the gravity stage's elastic steps
};

struct SolidStepOut {
  Status status = Status::elastic;
  bool fields = false;  // Sr and si below are the law's (elastic: unchanged)
  double Sr = 1.0, si = 0.0;
  double modulus = NAN;        // with `tangent`: the P-wave modulus of the tangent (Pa)
  bool small_surface = false;  // CASM-F: an LC return onto a small yield surface (counted)
  std::string message;         // failed: the state and the step, for the error message
};

class SolidMaterial {
 public:
  virtual ~SolidMaterial() = default;
  // The P-wave modulus at the initial state (Pa), for the first CFL step.
  virtual double initial_modulus(const MaterialState& st, double si) const = 0;
  // A P-wave modulus that holds through the run (Pa), or 0 when the law refreshes its own.
  virtual double constant_modulus() const { return 0.0; }
  // One step: st is updated in place unless the status is failed.
  virtual SolidStepOut integrate(MaterialState& st, const SolidStepIn& in) const = 0;
  // Thermal scenes: true when the law takes its suction from the temperature (suction(T), K to
  // Pa); otherwise the suction stays the body's prescribed one.
  virtual bool suction_follows_T() const { return false; }
  virtual double suction(double /*T*/) const { return 0.0; }
  // The liquid saturation at the suction si (Pa); 1 for a law without a retention curve.
  virtual double saturation(double /*si*/) const { return 1.0; }
  // The initial state at the stress sig and suction si (Pa), with the body's overrides I; false
  // when the law needs initial values that neither I nor the material file gives.
  virtual bool initial_state(MaterialState& st, const Vec6& sig, const MechInitialSpec& /*I*/,
                             double /*si*/) const {
    st.sig = sig;
    return true;
  }
  // The gravity stage's end (mechanical.loading.p0_reset): p0* = OCR max(p*, p0_min), s0 raised
  // to si, R through the stress (clipped to 1; outside set when it was beyond). False: the law
  // has no such reset and st is unchanged.
  virtual bool reset_p0(MaterialState& /*st*/, double /*si*/, double /*OCR*/, double /*p0_min*/,
                        bool& /*outside*/) const {
    return false;
  }
};

double pwave_modulus(double E, double nu);

// The thaw state of a thaw-elastic particle (docs/thaw-mechanism.md section 13.1), kept in
// MaterialState::ev_sp (CASM-F's SI strain, unused by this law; checkpointed with the state):
// frozen since the start, thawed (after the transfer of the overburden), refrozen.
enum class ThawState { frozen = 0, thawed = 1, refrozen = 2 };
inline ThawState thaw_state(const MaterialState& st) {
  return st.ev_sp > 1.5 ? ThawState::refrozen
                        : (st.ev_sp > 0.5 ? ThawState::thawed : ThawState::frozen);
}
inline void set_thaw_state(MaterialState& st, ThawState t) {
  st.ev_sp = double(int(t));
}

// The laws (one file each) and the registry that picks one by the material's type.
std::unique_ptr<SolidMaterial> make_elastic_material(const MechMaterialSpec& spec);
std::unique_ptr<SolidMaterial> make_casmf_material(const MechMaterialSpec& spec);
std::unique_ptr<SolidMaterial> make_thaw_elastic_material(const MechMaterialSpec& spec);
std::unique_ptr<SolidMaterial> make_solid_material(const MechMaterialSpec& spec);

}  // namespace casmf::sph
