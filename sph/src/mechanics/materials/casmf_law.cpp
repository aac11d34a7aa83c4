// CASM-F through libcasmf (docs/sph-model.md section 8): one integrate call per particle and
// step, with the temperatures of the step (the library owns the suction and the thermal strain)
// or a prescribed suction; a failure on a thawed particle whose yield surface has shrunk onto
// the origin becomes sigma* = 0.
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
  explicit CasmfMaterial(const MechMaterialSpec& s) : model_(s.model), plastic_(s.plastic) {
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
    if (r.status == Status::failed && st.p0 < Mechanics::kApexP0_Pa && in.T_np1 > kZeroCelsius) {
      // a thawed particle dilated until its yield surface has shrunk onto the origin
      // (free-surface particles of a thaw flow): sigma* = 0 is then the only admissible stress,
      // which is the return the library could not reach numerically
      for (int k = 0; k < 6; ++k) st.sig[k] = 0.0;
      out.apex_reset = true;
      return out;
    }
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
};

}  // namespace

std::unique_ptr<SolidMaterial> make_casmf_material(const MechMaterialSpec& spec) {
  return std::make_unique<CasmfMaterial>(spec);
}

}  // namespace casmf::sph
