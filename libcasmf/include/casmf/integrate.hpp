// One integration call per material point, in the manner of MFront/MGIS: state at n and the
// step's loading in; state at n+1, consistent tangent, status, iteration count and a proposed
// step factor out. No allocation inside the call.
#pragma once
#include <cstddef>

#include "casmf/parameters.hpp"
#include "casmf/tensor.hpp"

namespace casmf {

// Internal state of a material point. Stresses are solid-phase stresses sigma* (eq. 36).
struct MaterialState {
  Vec6 sig = Vec6::Zero();  // sigma*, Pa, tension-positive, order xx yy zz xy yz zx
  double p0 = 1e5;          // p0*, unfrozen pre-consolidation pressure, Pa
  double s0 = 1e6;          // SI threshold (maximum previous suction), Pa
  double R = 1.0;           // subloading ratio (0, 1]
  double e = 1.0;           // void ratio
  double ev_p = 0.0;        // accumulated plastic volumetric strain, both mechanisms (compr. +)
  double eq_p = 0.0;        // accumulated deviatoric plastic strain of the LC mechanism
  double ev_sp = 0.0;       // accumulated SI plastic volumetric strain (negative when heaving)
};

// The loading of one step. Temperatures in kelvin. The library subtracts the thermal strain
// (alpha_T/3) dT I and computes the suction from the temperature, unless prescribed_suction.
struct StepInput {
  Vec6 deps = Vec6::Zero();  // total strain increment, tensor components
  double T_n = 273.15;
  double T_np1 = 273.15;
  bool prescribed_suction = false;
  double si_n = 0.0;    // Pa, used when prescribed_suction
  double si_np1 = 0.0;  // Pa, used when prescribed_suction
};

enum class Status { elastic, plastic, substepped, apex, failed };
const char* status_name(Status s);

struct IntegrateOptions {
  double tolerance = 1e-10;   // Newton tolerance on the scaled residual
  int max_iterations = 30;    // per Newton solve
  int max_substep_level = 8;  // up to 2^level sub-steps before giving up
  bool tangent = true;        // compute the consistent tangent
  // Elasticity only (model/elasticity.hpp, eq. 38): no LC or SI mechanism, no tension cut; the
  // state keeps p0*, s0 and R. For material points that stay elastic (a rock layer) and for
  // elastic stages. The step is the closed-form elastic step that integrate takes inside the
  // yield surface.
  bool elastic_only = false;
  // Diagnostics: when set, the scaled residual norm of every Newton iterate is written here
  // (at most 64 entries; the count goes to *trace_count). Used to show quadratic convergence.
  double* trace = nullptr;
  int* trace_count = nullptr;
};

struct StepResult {
  MaterialState state;           // at n+1 (equal to the state at n when status == failed)
  Mat6 tangent = Mat6::Zero();   // d sigma*_{n+1} / d eps_{n+1}, tensor-component Voigt order
  Vec6 dsig_dsi = Vec6::Zero();  // d sigma*_{n+1} / d si_{n+1}, 1 (Pa per Pa)
  Vec6 dsig_dT = Vec6::Zero();   // d sigma*_{n+1} / d T_{n+1} at fixed total strain, Pa/K
  double si = 0.0;               // suction at n+1, Pa
  double Sr = 1.0;               // liquid saturation at n+1
  double pc = 0.0;               // pc(si) at n+1, Pa
  bool si_active = false;        // SI mechanism active in this step
  // LC return onto a yield surface small against the trial stress, solved in ln P
  // (docs/casmf-model.md, the return onto a small surface); status plastic
  bool small_surface = false;
  Status status = Status::elastic;
  int iterations = 0;        // Newton iterations (all sub-steps)
  int substeps = 1;          // sub-steps used
  double step_factor = 1.0;  // proposed scaling of the next step size
};

class CasmfModel {
 public:
  explicit CasmfModel(const CasmfParams& p);  // validates
  const CasmfParams& params() const { return p_; }

  StepResult integrate(const MaterialState& n, const StepInput& in,
                       const IntegrateOptions& opt = {}) const;
  // A block of material points: out[i] = integrate(n[i], in[i], opt) for i < count, the same
  // numbers as the one-point call (which stays the reference). Points are independent; the
  // caller may split blocks across threads. Consecutive points at the same end-of-step
  // temperature (or prescribed suction) share its suction terms, computed once.
  void integrate_many(const MaterialState* n, const StepInput* in, StepResult* out,
                      std::size_t count, const IntegrateOptions& opt = {}) const;

  // Helpers that callers use to build and report states.
  double suction(double T) const { return p_.sfcc.cc.suction(T); }
  double saturation(double si) const { return p_.sfcc.from_suction(si).Sr; }
  double pc(double p0, double si) const;
  // R of the subloading surface through the stress (p*, q) at suction si; +inf if P <= 0.
  double ratio_through(const Vec6& sig, double p0, double si) const;
  // An initial state from a stress; throws ParameterError("initial", ...) if outside the
  // reference surface or in tension beyond ps.
  MaterialState initial_state(const Vec6& sig, double p0, double s0, double e, double si) const;

  // Functions of the end-of-step suction alone (private to the library, src/step.hpp).
  struct SuctionTerms;

 private:
  // integrate with the suction terms of in given, into out (default-constructed on entry)
  void integrate_into(const MaterialState& n, const StepInput& in, const SuctionTerms& st,
                      const IntegrateOptions& opt, StepResult& out) const;
  // one step without sub-stepping
  void integrate_once(const MaterialState& n, const StepInput& in, const SuctionTerms& st,
                      const IntegrateOptions& opt, StepResult& out) const;
  CasmfParams p_;
  double ln_rc_ = 0.0;  // ln rc, once
};

}  // namespace casmf
