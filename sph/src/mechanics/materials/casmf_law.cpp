// CASM-F through libcasmf (docs/sph-model.md section 8): one integrate call per particle and
// step, with the temperatures of the step (the library owns the suction and the thermal strain)
// or a prescribed suction. A failure stops the run with the particle's state and step.
#include <sstream>
#include <stdexcept>

#include "casmf/relations/suction.hpp"
#include "mechanics/materials/solid_material.hpp"

namespace casmf::sph {

namespace {

std::string describe(const MaterialState& st, const StepInput& in) {
  std::ostringstream o;
  o.precision(17);
  o << "sig* = [";
  for (int k = 0; k < 6; ++k) o << (k ? ", " : "") << st.sig[k];
  o << "] Pa, p0* = " << st.p0 << " Pa, s0 = " << st.s0 << " Pa, R = " << st.R << ", e = " << st.e
    << ", ev_p = " << st.ev_p << ", eq_p = " << st.eq_p << ", ev_sp = " << st.ev_sp << "; deps = [";
  for (int k = 0; k < 6; ++k) o << (k ? ", " : "") << in.deps[k];
  if (in.prescribed_suction)
    o << "], si = " << in.si_n << " -> " << in.si_np1 << " Pa";
  else
    o << "], T = " << in.T_n - kZeroCelsius << " -> " << in.T_np1 - kZeroCelsius
      << " degC (suction from T)";
  return o.str();
}

class CasmfMaterial final : public SolidMaterial {
 public:
  explicit CasmfMaterial(const MechMaterialSpec& s)
      : model_(s.model), plastic_(s.plastic), p0_(s.p0), s0_(s.s0), e0_(s.e0), OCR_(s.OCR) {
    if (!model_)
      throw std::invalid_argument("casm-f material \"" + s.file + "\": no model was read");
  }
  double initial_modulus(const MaterialState& st, double si) const override {
    StepInput in;
    in.prescribed_suction = true;
    in.si_n = in.si_np1 = si;
    const StepResult r = model_->integrate(st, in);
    return std::max(r.tangent(0, 0), r.tangent(1, 1));
  }
  bool suction_follows_T() const override { return true; }
  double suction(double T) const override { return model_->suction(T); }
  double saturation(double si) const override { return model_->saturation(si); }
  bool initial_state(MaterialState& st, const Vec6& sig, const MechInitialSpec& I,
                     double si) const override {
    const double p0 = !std::isnan(I.p0) ? I.p0 : !std::isnan(p0_) ? p0_ : OCR_ * I.p_star;
    const double s0 = std::max(!std::isnan(I.s0) ? I.s0 : s0_, si);
    const double e0 = !std::isnan(I.e0) ? I.e0 : e0_;
    if (std::isnan(p0) || std::isnan(s0) || std::isnan(e0)) return false;
    st = model_->initial_state(sig, p0, s0, e0, si);
    return true;
  }
  bool reset_p0(MaterialState& st, double si, double OCR, double p0_min,
                bool& outside) const override {
    if (!plastic_) return false;
    st.p0 = OCR * std::max(mean_pressure(st.sig), p0_min);
    st.s0 = std::max(st.s0, si);
    const double R = model_->ratio_through(st.sig, st.p0, si);
    outside = !(R <= 1.0);
    st.R = std::isfinite(R) ? std::min(R, 1.0) : 1.0;
    return true;
  }
  SolidStepOut integrate(MaterialState& st, const SolidStepIn& s) const override {
    StepInput in;
    in.deps = s.deps;
    if (s.thermal) {
      in.T_n = s.T_n;
      in.T_np1 = s.T_np1;
    } else {
      in.prescribed_suction = true;
      in.si_n = in.si_np1 = s.si;
    }
    IntegrateOptions opt;
    opt.tangent = s.tangent;
    opt.elastic_only = s.elastic_only || !plastic_;
    const StepResult r = model_->integrate(st, in, opt);
    SolidStepOut out;
    out.status = r.status;
    // A thawed, loosened particle (p0* of Pa or less) takes the library's own answer: the apex
    // when it dilates, the return onto its small surface when it compacts (docs/casmf-model.md,
    // the return onto a small surface), both with the hardening laws applied.
    out.small_surface = r.small_surface;
    if (r.status == Status::failed) {
      out.message = describe(st, in);
      return out;
    }
    st = r.state;
    out.fields = true;
    out.Sr = r.Sr;
    out.si = r.si;
    if (s.tangent) out.modulus = std::max(r.tangent(0, 0), r.tangent(1, 1));
    return out;
  }

 private:
  std::shared_ptr<const CasmfModel> model_;
  const bool plastic_;
  const double p0_, s0_, e0_, OCR_;  // the initial-state defaults of the material file
};

}  // namespace

std::unique_ptr<SolidMaterial> make_casmf_material(const MechMaterialSpec& spec) {
  return std::make_unique<CasmfMaterial>(spec);
}

}  // namespace casmf::sph
