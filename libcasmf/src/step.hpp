// The pieces of one integration call (private; docs/casmf-model.md, the integration call):
// the suction terms of the step, the elastic predictor, and the four ways a step ends (closed-form
// elastic, SI alone, apex, LC return by Newton). CasmfModel::integrate_once
// (return_mapping.cpp) strings them together; integrate_many shares the suction terms between
// points at the same temperature.
#pragma once
#include "casmf/integrate.hpp"
#include "casmf/model/elasticity.hpp"
#include "residual.hpp"

namespace casmf {

// Functions of the end-of-step temperature (or prescribed suction) alone: the same for every
// point of a block at the same temperature.
struct CasmfModel::SuctionTerms {
  double si = 0.0;      // suction at n+1, Pa
  double dsi_dT = 0.0;  // d si / d T_{n+1}, Pa/K (0 when prescribed)
  double Sr = 1.0, dSr = 0.0;
  double lam = 0.0, dlam = 0.0;  // lambda(si) and d lambda / d si
};

namespace detail {

CasmfModel::SuctionTerms suction_terms(const CasmfParams& P, const StepInput& in);

// The elastic predictor of a step and everything the ways of ending it share.
struct Step {
  const MaterialState* n = nullptr;
  const StepInput* in = nullptr;
  const IntegrateOptions* opt = nullptr;
  Ctx c;
  Vec6 sn, de;                   // deviators of sigma*_n and of the mechanical strain increment
  double si1, dsi_dT, Sr1, lam;  // suction terms at n+1
  double ps;                     // kt si_{n+1}
  double dls0;                   // SI multiplier of the elastic predictor (0 if SI inactive)
  ElasticStep<Dual<2>> el_d;     // trial p and K_sec with d/d eps_v and d/d si
  double el_p, q_tr, pc_tr;      // trial p*, q and pc
};

void predict(const CasmfParams& P, double ln_rc, const MaterialState& n, const StepInput& in,
             const CasmfModel::SuctionTerms& st, const IntegrateOptions& opt, Step& s);

// Inside the yield surface: stress and tangent in closed form. pc is the trial pc.
void elastic_closed_form(const Step& s, StepResult& out);
// Return to the apex (p* = -ps, q = 0). Returns false if the apex is not a consistent answer
// (compaction) when require_dilation.
bool apex_return(const Step& s, bool require_dilation, StepResult& out);
// s0_{n+1} at a solution: the unknown's value if SI is active, else the hardening law's.
double s0_value(const Ctx& c, const Linearised& e);
// The state, pc and (if wanted) tangent at a converged residual E at X.
void finish(const Step& s, const double* X, const Linearised& E, bool full, Status st,
            StepResult& out);
// LC plastic: Newton, with the SI mechanism and the Rowe corner switched until the active set
// is consistent; fills out (status failed if no consistent solution).
void lc_return(Step& s, StepResult& out);
// LC plastic onto a surface small against the trial stress (compaction, SI inactive), solved in
// ln P (log_return.cpp); false if it finds no solution of the residual within tolerance.
bool small_surface_return(Step& s, StepResult& out);

}  // namespace detail
}  // namespace casmf
