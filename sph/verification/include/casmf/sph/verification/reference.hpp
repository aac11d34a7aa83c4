// Reference solutions of the verification scenes (the cases of docs/sph-heat-results.md).
#pragma once
#include <functional>
#include <vector>

#include "casmf/sph/heat_material.hpp"

namespace casmf::sph {

// A piecewise-constant initial profile on [0, L]: value v on [a, b).
struct Piece {
  double a, b, v;
};

// Linear conduction with zero-flux ends at x = 0 and L: cosine series (diffusivity alpha).
double conduction_series(const std::vector<Piece>& init, double L, double alpha, double x,
                         double t);

// Fine 1D finite-volume solution of C dT/dt = d/dx(lambda(T) dT/dx), zero-flux ends, harmonic
// face conductivities, BDF2 in time with Picard iterations. Returns cell-centre values (degC)
// at time t on `cells` cells; sample with fv_sample.
std::vector<double> fv_conduction(const std::vector<Piece>& init, double L, double rho_c,
                                  const ConductivityLaw& law, int cells, double t, double dt);
double fv_sample(const std::vector<double>& T, double L, double x);

// van Genuchten & Alves (1982) finite column, inlet held at Te (relative to the initial value),
// zero gradient at x = L (the paper's eq. 87 with its missing factor Te restored):
// R dT/dt = D d2T/dx2 - w dT/dx.
double advection_vga(double x, double t, double R, double w, double D, double L, double Te);

// Two-phase Neumann solution: surface at Ts, initial T0 > Tf, front at X = 2 mu sqrt(alpha_f t).
struct Neumann {
  double Ts, T0, Tf;     // K or degC, consistently
  double lambda_f, C_f;  // frozen conductivity and capacity
  double lambda_u, C_u;  // unfrozen
  double L_v;            // latent heat per unit volume (J/m^3)
  double mu = 0.0;
  void solve();
  double front(double t) const;
  double T(double x, double t) const;
};

}  // namespace casmf::sph
