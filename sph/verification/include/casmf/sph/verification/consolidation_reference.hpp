// Closed-form references for two 1D consolidation columns (docs/consolidation-references.md):
// Terzaghi with storage, and the thermo-elastic column of Lian et al. 2025 section 5.4 (after
// Aboustit et al. 1985) as OUR equations state it. Column of height L, y upward from the fixed,
// impermeable, adiabatic bottom y = 0 to the drained (and heated) top y = L. Tension-positive
// stress, pl positive in compression, uy positive upward. No gravity: pl is the excess over
// hydrostatic.
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

namespace casmf::sph {

// The unit column 0 <= zeta <= 1, drained at zeta = 0 and impermeable at zeta = 1, starting
// from a unit value: f is the fraction left at (zeta, T), F = int_zeta^1 f the amount left
// below zeta. Both share the eigenfunctions sin(Mm zeta), Mm = pi (2m + 1) / 2:
//   f = sum (2/Mm) sin(Mm zeta) exp(-Mm^2 T),   F = sum (2/Mm^2) cos(Mm zeta) exp(-Mm^2 T).
struct UnitColumn {
  double f = 0.0, F = 0.0;
};
// Fourier series, as many terms as keep the truncation below 1e-12 (grows as 1/sqrt(T)).
UnitColumn unit_column_series(double zeta, double T);
// Method of images (erfc and its integral), fast for small T.
UnitColumn unit_column_images(double zeta, double T);
// The series for T >= 0.01, the images below; T <= 0 is the start (f = 1 inside, 0 at zeta = 0).
UnitColumn unit_column(double zeta, double T);

// Degree of consolidation U = 1 - sum (2/Mm^2) exp(-Mm^2 Tv).
double terzaghi_degree(double Tv);

// 1D oedometric moduli.
double constrained_modulus(double E, double nu);
double bulk_modulus(double E, double nu);

struct TerzaghiSpec {
  double L = 1.0;  // column height (m)
  double q = 1e3;  // surcharge on the top from t = 0 (Pa)
  double E = 1e7, nu = 0.3;
  double k = 1e-8;  // hydraulic conductivity (m/s)
  double gamma_w = 9810.0;
  double n = 0.4;   // porosity
  double Kl = 0.0;  // water bulk modulus (Pa); 0 or infinity: incompressible
};

// Terzaghi with storage S = 1/M + n/Kl: S dpl/dt = (k/gamma_w) d2pl/dy2 after the jump to
// p0 = B q at t = 0+. Times t <= 0 evaluate at 0+ (the load applied, no drainage yet).
class Terzaghi {
 public:
  explicit Terzaghi(const TerzaghiSpec& s);
  const TerzaghiSpec& spec() const { return s_; }
  double M() const { return M_; }
  double storage() const { return S_; }
  double B() const { return (1.0 / M_) / S_; }
  double c_v() const { return s_.k / (s_.gamma_w * S_); }
  double Tv(double t) const { return c_v() * t / (s_.L * s_.L); }
  double time_for_Tv(double Tv) const { return Tv * s_.L * s_.L / c_v(); }
  double pl(double y, double t) const;
  // From the state before loading, so the instantaneous -(q - p0) y / M is included.
  double uy(double y, double t) const;
  double degree(double t) const { return terzaghi_degree(Tv(t)); }

 private:
  TerzaghiSpec s_;
  double M_, S_;
};

struct ThermoelasticSpec {
  double L = 7.0, q = 1e3;  // m, Pa (carried by the water at t = 0+)
  double E = 6e6, nu = 0.4;
  double k = 4e-3, gamma_w = 9810.0;
  double n = 0.2;                       // porosity (enters with the storage n / Kl)
  double Kl = 0.0;                      // water bulk modulus (Pa); 0 or infinity: incompressible
  double lambda = 86.3e3, C = 167.2e3;  // W/m/K, J/m^3/K
  double beta = 9e-7;                   // volumetric skeleton expansion (1/K)
  double dT0 = 50.0;                    // step of the top temperature at t = 0 (K)
};

// Heat dT/dt = kappa d2T/dy2 (decoupled) and dpl/dt = c_v d2pl/dy2 - B K beta dtheta/dt with
// storage S = 1/M + n/Kl, c_v = k / (gamma_w S), B = 1 / (M S) (1 and k M / gamma_w for
// incompressible water), pl = B q at t = 0+; skeleton sigma*_yy = M eps_yy - K beta theta. Heating
// expands the skeleton and draws water in, so it lowers pl (Aboustit's mixture raises it: see the
// docs).
class Thermoelastic {
 public:
  explicit Thermoelastic(const ThermoelasticSpec& s);
  const ThermoelasticSpec& spec() const { return s_; }
  double M() const { return M_; }
  double K() const { return K_; }
  double B() const { return (1.0 / M_) / S_; }
  double c_v() const { return s_.k / (s_.gamma_w * S_); }
  double kappa() const { return s_.lambda / s_.C; }
  double Tv(double t) const { return c_v() * t / (s_.L * s_.L); }
  double time_for_Tv(double Tv) const { return Tv * s_.L * s_.L / c_v(); }
  double theta(double y, double t) const;  // T - T0
  double pl(double y, double t) const;
  double uy(double y, double t) const;  // from before loading; t <= 0: the undrained t = 0+

 private:
  // The coupling sums over sin and cos (the thermal source's share of pl and of its integral).
  UnitColumn coupling(double zeta, double t) const;
  ThermoelasticSpec s_;
  double M_, K_, S_;
};

// A consolidation column scene (terzaghi*.json, thermoelastic_consolidation.json) resized for
// a resolution study: spacing dx, six particles wide (narrower columns lose stability), the
// 7 m height kept, the centre-line profile on the particle rows, output times at the given Tv
// (t = Tv L^2 / c_v, c_v in m^2/s), probes dropped, no VTU files.
nlohmann::json consolidation_column(nlohmann::json scene, double dx, const std::vector<double>& Tv,
                                    double c_v);

}  // namespace casmf::sph
