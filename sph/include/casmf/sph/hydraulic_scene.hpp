// Scene keys of the "hydraulic" physics (pore water, docs/sph-model.md section 5), read from the
// scene's "hydraulic" object by read_hydraulic (docs/sph-scenes.md, "Hydraulic physics").
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "casmf/sph/linear_solver.hpp"

#include "casmf/relations/permeability.hpp"

namespace casmf::sph {

struct Scene;

// hydraulic.materials.X.permeability: the law of k (hydraulic_permeability.hpp)
enum class PermeabilityType { constant, material_file, impedance };

struct HydraulicMaterial {
  PermeabilityType type = PermeabilityType::constant;
  double k_unfrozen = 0.0;  // hydraulic conductivity, m/s (constant per state; impedance: ksat)
  double k_frozen = 0.0;
  std::optional<Permeability> relation;  // libcasmf's k(Sr, e), from the material file
  double void_ratio = 0.0;               // e = n / (1 - n), for the relation
  double Omega = 0.0;                    // impedance factor (-)
  double k_min_ratio = 0.0;              // impedance floor k_min / ksat (-)
};

struct HydraulicBoundary {
  enum class Type { impermeable, drained };
  std::string boundary;  // name of a scene boundary (a mirrored face)
  Type type = Type::impermeable;
  double pl = 0.0;  // drained: prescribed pore pressure, Pa
};

struct HydraulicReferenceSpec {
  std::string type;        // freezing_column_fv
  int cells = 400;         // finite-volume cells over the column
  double scale_T_K = 1.0;  // error scales
  double scale_pl_Pa = 1e4;
  double dt_s = 0.0;  // reference step; 0: end / 20000
};

// hydraulic.integrator: explicit Euler, the three-point integration, or backward Euler.
enum class WaterIntegrator { explicit_step, tpi, implicit };
const char* name(WaterIntegrator i);  // the scene file's name

struct HydraulicSpec {
  WaterIntegrator integrator = WaterIntegrator::tpi;
  double alpha = 0.5;               // TPI extrapolation factor
  int sweeps = 1;                   // TPI relaxation sweeps per step (rigid scenes)
  bool tpi_storage_pstar = false;   // true: the printed eq. 76 storage C p*_i / dt
  double linear_tolerance = 1e-10;  // implicit: relative residual of the linear solve
  LinearSolver linear_solver = LinearSolver::bicgstab_ilu0;  // implicit
  double Kl = 0.0;  // water bulk modulus, Pa; 0: incompressible (TPI; implicit without mechanics)
  double g = 9.81;  // m/s^2
  double rho_l = 1000.0;  // kg/m^3 (gamma_w = rho_l g)
  double Cs_u = 4e-6;     // eq. 70 storage added when pl < 0, 1/Pa
  bool negative_pressure_stabilisation = true;
  double dT_tol = 0.0;                       // frozen when T < Tf - dT_tol, K
  bool thaw_front_impermeable = false;       // T-e
  int shepard_every = 0;                     // Shepard filter of pl every m steps (0: never)
  double cfl = 0.1;                          // explicit hydraulic step factor
  double dt_max = 0.0;                       // cap on the coupled step, s (0: none)
  std::vector<HydraulicMaterial> materials;  // parallel to Scene::materials
  std::vector<HydraulicBoundary> boundaries;
  bool ponding = false;
  std::string ponding_boundary;
  bool ponding_surface = false;  // ponding on the detected free-surface particles
  double ponding_head = -0.1;    // m
  // initial pore pressure: hydrostatic below a water table, or uniform
  bool water_table = false;
  double water_table_y = 0.0;  // m
  double pl0 = 0.0;            // Pa (uniform, or above the table)
  std::optional<HydraulicReferenceSpec> reference;
  // false: pl is the excess over hydrostatic and the head has no elevation term (verification
  // problems that leave out the water's weight); the flow law keeps gamma_w
  bool elevation_head = true;
  // "elevation_head": "gravity": the elevation term of the head is -rho_l g . x along the
  // mechanical gravity vector g (set by the scene reader from mechanical.gravity_m_s2), so that
  // on a strip under tilted gravity the head falls along the strip (docs/sph-scenes.md)
  bool head_along_gravity = false;
  std::array<double, 2> head_gradient{0.0, 0.0};  // d(elevation term)/dx, /dy (Pa/m)
  double gamma_w() const { return rho_l * g; }
  // the y and x coefficients of the elevation term (Pa/m)
  double head_gamma() const {
    return head_along_gravity ? head_gradient[1] : elevation_head ? gamma_w() : 0.0;
  }
  double head_gamma_x() const { return head_along_gravity ? head_gradient[0] : 0.0; }
};

}  // namespace casmf::sph
