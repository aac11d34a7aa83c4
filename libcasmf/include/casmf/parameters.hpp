// CASM-F material parameters (SI units) and their validation.
#pragma once
#include <stdexcept>
#include <string>

#include "casmf/relations/sfcc.hpp"

namespace casmf {

enum class FlowRule { rowe, associated };
enum class SubloadingForm { apex, literal };

// A parameter that breaks a rule: names the key, what was expected and the unit.
class ParameterError : public std::runtime_error {
 public:
  ParameterError(std::string key, const std::string& what)
      : std::runtime_error(key + ": " + what), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

struct CasmfParams {
  double lambda0 = 0.25;   // compression index (-)
  double kappa = 0.05;     // swelling index (-)
  double kappa_s = 0.001;  // swelling index of the SI mechanism (-)
  double Ki = 30e6;        // ice bring-up stiffness, Pa
  double nu = 0.33;        // Poisson ratio
  double M = 0.75;         // critical-state stress ratio
  double kt = 0.1;         // cohesion from ice bonding, ps = kt si
  double r = 0.9;          // LC stiffness coefficient (-)
  double beta = 0.825e-6;  // LC stiffness coefficient, 1/Pa
  double Pr = 5e3;         // reference pressure, Pa
  double rc = 1.75;        // CASM spacing ratio
  double nc = 2.0;         // CASM shape exponent
  double R0 = 100.0;       // subloading evolution rate
  bool subloading = true;
  FlowRule flow_rule = FlowRule::rowe;
  SubloadingForm subloading_form = SubloadingForm::apex;
  double p_min = 1e3;    // floor of p* in the elastic stiffness, Pa
  double alpha_T = 0.0;  // volumetric thermal expansion coefficient, 1/K
  FreezingCurve sfcc;    // freezing curve, freezing point, latent heat, ice density

  // Throws ParameterError naming the first key that breaks a rule.
  void validate() const;

  // Derived quantities used in the hot path.
  double ln_rc() const;
  double shear_factor() const { return 3.0 * (1.0 - 2.0 * nu) / (2.0 * (1.0 + nu)); }
  // lambda(si) of eq. 43 (lambda_si of model/yield.hpp, the one definition).
  double lambda_of(double si) const;
};

}  // namespace casmf
