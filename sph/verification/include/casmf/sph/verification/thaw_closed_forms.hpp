// Closed forms of the thaw mechanism (docs/thaw-mechanism.md): the Neumann thaw front, the
// Morgenstern-Nixon thaw consolidation of a column, and the infinite thawing slope of McRoberts
// and Morgenstern, with the friction angle from CASM-F's critical-state ratio M.
// SI units; stresses and pore pressures compression-positive; x is depth below the thawed,
// drained surface. Bad input throws std::invalid_argument naming it (with its unit); see also
// neumann_thaw_alpha_newton and ThawConsolidation::degree_of_consolidation.
#pragma once

namespace casmf::sph::verification {

// ---------------------------------------------------------------------------------------------
// 1. The thaw front: X(t) = alpha sqrt(t)
// ---------------------------------------------------------------------------------------------

// A half-space of frozen soil at Ti <= Tf whose surface x = 0 is held at Ts > Tf from t = 0.
// Temperatures in degC or K (consistently); conductivities in W/m/K; capacities (without latent
// heat) in J/m^3/K; L_v is the latent heat released per unit volume of soil when it thaws
// (J/m^3, e.g. n rho_i S_i L_f).
struct ThawColumn {
  double Ts = 5.0, Ti = -5.0, Tf = 0.0;
  double lambda_thawed = 1.0, C_thawed = 3e6;
  double lambda_frozen = 2.0, C_frozen = 2e6;
  double L_v = 1e8;
};

// The Stefan condition at the front as a residual in alpha (m/s^0.5), W/m^2 times sqrt(s):
//   g(alpha) = L_v alpha / 2 - heat in from the thawed side + heat out into the frozen side,
// zero at the Neumann alpha and increasing in alpha (docs/thaw-mechanism.md, section 2).
double neumann_thaw_residual(const ThawColumn& c, double alpha);
// d g / d alpha, in closed form (for Newton).
double neumann_thaw_residual_slope(const ThawColumn& c, double alpha);
// The two-phase Neumann alpha by bisection on g (to a relative width of 1e-14). Ti = Tf gives
// the one-phase solution (no sensible heat in the frozen zone).
double neumann_thaw_alpha(const ThawColumn& c);
// The same root by Newton's method from the quasi-steady (Stefan) estimate, an independent
// route to the same number (throws std::runtime_error if Newton does not converge).
double neumann_thaw_alpha_newton(const ThawColumn& c);
// The quasi-steady limit (no sensible heat anywhere): alpha = sqrt(2 lambda_t (Ts - Tf) / L_v).
double stefan_thaw_alpha(const ThawColumn& c);
// The temperature of the Neumann solution at depth x >= 0 and time t > 0 for a given alpha.
double neumann_thaw_temperature(const ThawColumn& c, double alpha, double x, double t);

// ---------------------------------------------------------------------------------------------
// 2. Thaw consolidation (Morgenstern and Nixon): the thawed layer 0 < x < X(t) consolidates
// under its own buoyant weight gamma' x with constant mv and k; the frozen soil below carries
// no excess pore pressure and passes no water; the surface is drained.
// ---------------------------------------------------------------------------------------------

// cv = k / (mv gamma_w) (m^2/s): k hydraulic conductivity (m/s), mv coefficient of volume
// compressibility (1/Pa). `storage` (1/Pa, default 0) adds a compressible pore fluid,
// cv = k / ((mv + storage) gamma_w); the closed forms below assume storage = 0.
double consolidation_coefficient(double k, double mv, double gamma_w, double storage = 0.0);
// R = alpha / (2 sqrt(cv)).
double thaw_consolidation_ratio(double alpha, double cv);

struct ThawConsolidation {
  double alpha = 1e-3;         // front coefficient, X = alpha sqrt(t) (m/s^0.5)
  double cv = 1e-6;            // coefficient of consolidation (m^2/s)
  double mv = 1e-6;            // coefficient of volume compressibility (1/Pa)
  double gamma_buoyant = 1e4;  // gamma' = gamma_sat - gamma_w (N/m^3)
  double sigma0 = 0.0;         // residual effective stress of just-thawed soil (Pa)

  double R() const;
  double front(double t) const;  // X (m)
  // The excess pore pressure (Pa) at depth x (0 <= x <= X(t)); 0 below the front:
  //   u = gamma' x / (1 + 1/(2R^2)) - sigma0 erf(x / (2 sqrt(cv t))) / D(R),
  //   D(R) = erf R + exp(-R^2) / (sqrt(pi) R).
  double excess_pore_pressure(double x, double t) const;
  double front_pore_pressure(double t) const;  // u at x = X(t)
  // u(X) / (gamma' X) with sigma0 = 0: 1 / (1 + 1/(2R^2)), the same at every time.
  double normalised_front_pressure() const;
  double effective_stress(double x, double t) const;  // gamma' x - u (Pa)
  // The consolidation settlement (m): int_0^X mv (sigma' - sigma0) dx (the thaw strain of the
  // phase change excluded), and its rate (m/s) = mv cv du/dx at the surface.
  double settlement(double t) const;
  double settlement_rate(double t) const;
  // The drained settlement of the same thawed thickness, mv (gamma' X^2 / 2 - sigma0 X), and the
  // degree of consolidation U = settlement / drained settlement (= 1 / (1 + 2 R^2) at sigma0 = 0).
  double drained_settlement(double t) const;
  double degree_of_consolidation(double t) const;
};

// ---------------------------------------------------------------------------------------------
// 3. The infinite thawing slope (McRoberts and Morgenstern): a thawed layer parallel to a slope
// of angle beta, seepage parallel to the surface with the water table at the surface, cohesion
// zero, the excess pore pressure of section 2 on planes parallel to the surface.
// ---------------------------------------------------------------------------------------------

// FS = (gamma'/gamma_sat) (tan phi' / tan beta) / (1 + 2 R^2); angles through their tangents.
double fs_thawing_slope(double gamma_buoyant, double gamma_sat, double tan_phi, double tan_beta,
                        double R);
// R -> 0: FS = (gamma'/gamma_sat) tan phi' / tan beta.
double fs_drained_seepage(double gamma_buoyant, double gamma_sat, double tan_phi, double tan_beta);
// No pore water at all: FS = tan phi' / tan beta.
double fs_dry(double tan_phi, double tan_beta);
// The slope whose thawed layer has FS = target (1 by default):
//   tan beta* = (gamma'/gamma_sat) tan phi' / (target (1 + 2 R^2)).
double transition_tan_beta(double gamma_buoyant, double gamma_sat, double tan_phi, double R,
                           double target_fs = 1.0);

// ---------------------------------------------------------------------------------------------
// 4. phi' from CASM-F's critical-state ratio M (q = M p' at critical state, q the von Mises
// invariant: a circle in the deviatoric plane).
// ---------------------------------------------------------------------------------------------

// Triaxial compression (sigma2 = sigma3): sin phi' = 3M / (6 + M).
double sin_phi_triaxial_compression(double M);
// Triaxial extension (sigma1 = sigma2): sin phi' = 3M / (6 - M) (M < 3).
double sin_phi_triaxial_extension(double M);
// Plane strain at critical state: isochoric plastic flow along the deviatoric stress with
// d eps_2 = 0 needs s_2 = 0, so sigma2 = (sigma1 + sigma3)/2 and sin phi'_ps = M / sqrt(3).
double sin_phi_plane_strain(double M);
// The obliquity tau / sigma'_n that the infinite slope can carry, for the strip in plane
// strain: steady simple shear parallel to the slope at critical state (deviatoric stress
// coaxial with the simple-shear strain rate: only the shear component) gives
// tau / sigma'_n = M / sqrt(3) = sin phi'_ps (not tan phi'_ps).
double tan_phi_simple_shear(double M);
// The largest tau / sigma'_n of any stress inside the critical-state cone q <= M p' on a plane
// of given normal stress (free in-plane and out-of-plane normal stresses, the lower bound):
//   M / sqrt(3 - 4 M^2 / 3) (M < 1.5).
double tan_phi_lower_bound(double M);

// Helpers: tan of the angle whose sine is s; the von Mises q / p of principal stresses
// (compression-positive).
double tan_from_sin(double s);
double stress_ratio_q_over_p(double s1, double s2, double s3);

}  // namespace casmf::sph::verification
