// The hydraulic kernel: pore-water pressure pl of eqs. 21/23 (frozen/unfrozen, one predicate
// T < Tf - dT_tol), written with the total head phi = pl + gamma_w y (y upward):
//   gamma_w C dpl/dt = div(k grad phi) - E + gamma_w s,   C = n Sr / Kl (+ Cs_u when pl < 0),
//   s = -n (1 - eta) Ti dT/dt - f div v_s,   eta = rho_i / rho_l,   f = Sr + eta Si (frozen), 1,
// k the hydraulic conductivity (m/s), E the first-order correction of eq. 53. Pair
// coefficients A_ij = 4 k_i k_j / (k_i + k_j) lw_ij (harmonic mean, the heat kernel's form).
// Three updates: explicit Euler, the three-point integration (TPI, eqs. 76-78, docs/sph-model.md
// section 6.2), and backward Euler with one sparse linear solve per step (hydraulic_implicit.cpp),
// which has no step limit. div v_s is an optional per-real-particle array (1/s) set by the
// mechanics; null: rigid.
#pragma once
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "casmf/sph/heat_material.hpp"
#include "casmf/sph/hydraulic_permeability.hpp"
#include "casmf/sph/hydraulic_scene.hpp"
#include "casmf/sph/kernel.hpp"
#include "casmf/sph/operators.hpp"
#include "casmf/sph/sparse_solve.hpp"

namespace casmf::sph {

class HydraulicKernel {
 public:
  // mirror_mode per particle: 0 real, 1 head copy of source (impermeable), 2 antisymmetric
  // about drained_pl (drained face); ponding: real particles that take the ponding head.
  HydraulicKernel(Particles<2>& P, const NeighbourList& L, const PairGeometry<2>& G,
                  const CubicSpline<2>& K, const std::vector<HeatMaterial>& mats,
                  const HydraulicSpec& spec, std::vector<std::uint8_t> mirror_mode,
                  std::vector<double> drained_pl, std::vector<std::uint8_t> ponding);

  // Frozen flags, permeabilities, ponding values and mirror pressures from T (K) and Sr (all
  // particles; the heat kernel's properties() must have been called).
  void update_state(const std::vector<double>& T, const std::vector<double>& Sr);
  // Phase-change rate of the step: rate_i = n (1 - eta) (Sr_new - Sr_old) / dt for particles
  // frozen at either end of the step (the chord of n (1 - eta) Ti dT/dt), else 0.
  void set_phase_change(const std::vector<double>& Sr_old, const std::vector<double>& Sr_new,
                        const std::vector<std::uint8_t>& frozen_old, double dt);
  void explicit_step(double dt);
  void tpi_step(double dt);
  // Backward Euler: every pair term at p^{n+1}, one sparse solve (BiCGSTAB, Jacobi then an
  // incomplete LU, SparseLU if both stall); no step limit.
  void implicit_step(double dt);
  void shepard();
  // Largest stable explicit step C_CFL * min gamma_w C h^2 / k (docs/sph-model.md section 6.1,
  // corrected eq. 64).
  double explicit_limit(double h) const;
  // Water + ice mass of the real particles, kg per m depth: n (rho_l Sr + rho_i Si) plus the
  // water stored by compressibility, rho_l sum of V C dpl accumulated step by step (the
  // storage term exactly as the update applies it, eq. 70's Cs_u included).
  double water_mass(const std::vector<double>& Sr) const;
  void apply_mirrors(std::vector<double>& p) const;
  // Undrained split (coupled implicit water). begin_undrained: per real particle the pore
  // pressure's undrained response to the solid's volumetric strain, f / C (Pa; 0 where pl is
  // held or C = 0), with C the storage at p^n, kept for the step. end_undrained: takes the
  // pressures the mechanics reached (p*), books the storage C (p* - p^n), and makes the next
  // implicit_step start from p* with that same C.
  void begin_undrained(std::vector<double>& M);
  void end_undrained(const std::vector<double>& p_star);
  // The Darcy flux of every real particle into q_darcy, q_i = -(k_i / gamma_w) grad(phi)_i with
  // the corrected gradient of eq. 52 of the total head phi = pl + gamma_w y (Pa; without the
  // elevation term when elevation_head is off), mirrors included (docs/sph-model.md section 3.6).
  void darcy_flux();

  std::vector<double> q_darcy;  // 2 per real particle, m/s (filled by darcy_flux)

  // the store's hydraulic block (Particles::pl, k, frozen), borrowed
  std::vector<double>& pl;               // Pa
  std::vector<double>& k;                // m/s
  std::vector<std::uint8_t>& frozen;     // T < Tf - dT_tol
  std::vector<double> pl_prev, pl_init;  // Pa: the last step's and the initial pressures
  std::vector<std::uint8_t> fixed;
  std::vector<double> phase_rate;  // per real particle, 1/s
  const double* div_vs = nullptr;  // per real particle, 1/s (mechanics); null: rigid
  double inflow_volume = 0.0;      // water volume in through drained faces, m^3 per m
  double stored_volume = 0.0;      // sum of V C dpl, m^3 per m
  long sweeps_done = 0;
  LinearCounters linear;  // the implicit solves
  double wall_s = 0.0;    // time spent in the pore-water updates (set by the time loop)
  double mass0 = 0.0;     // water_mass at the start of the run

 private:
  double storage(std::size_t i) const;  // C (1/Pa)
  double source(std::size_t i) const;   // s (1/s)
  // the inflow and storage of an implicit step (p_old: the real pressures before it)
  void book_implicit(double dt, const std::vector<double>& C, const std::vector<double>& p_old);
  // Sum over pairs: sumA, sum A (p_j + gamma y_j - gamma y_i), first-order term E; with bA,
  // the sums of A and A phi_j over pairs with drained mirrors and fixed particles.
  void pairs(std::size_t i, const std::vector<double>& p, double& sumA, double& num, double& E,
             double* bA, double* bphi) const;

  Particles<2>& P_;
  const NeighbourList& L_;
  const PairGeometry<2>& G_;
  const CubicSpline<2>& K_;
  const std::vector<HeatMaterial>& mats_;
  const HydraulicSpec& s_;
  std::vector<std::unique_ptr<PermeabilityLaw>> laws_;  // one per scene material
  std::vector<std::uint8_t> mode_, ponding_;
  std::vector<double> drained_pl_, Sr_;
  std::vector<double> work_, star_;
  std::vector<double> split_C_;  // storage at p^n of an undrained step (begin_undrained)
  bool split_ = false;           // the next implicit_step uses split_C_
};

}  // namespace casmf::sph
