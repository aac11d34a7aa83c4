// A scene: geometry, materials, boundary conditions, physics, initial fields, time control and
// outputs, read from JSON and validated key by key (docs/sph-scenes.md is the schema).
#pragma once
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "casmf/sph/heat_material.hpp"
#include "casmf/sph/hydraulic_scene.hpp"

namespace casmf::sph {

enum class Side { x_min = 0, x_max = 1, y_min = 2, y_max = 3 };

// time.integrator: explicit (scheme euler or ssprk3), cvode (BDF, thermal-only scenes) or
// implicit (backward Euler in the enthalpy form); time.scheme of the explicit integrator.
enum class HeatIntegrator { explicit_step, cvode, implicit };
enum class HeatScheme { euler, ssprk3 };
// The scene file's name of each (summary.json and --check print it).
const char* name(HeatIntegrator i);
const char* name(HeatScheme s);

struct MechanicalSpec;  // mechanics.hpp
struct CouplingSpec;    // coupling.hpp

struct Layer {
  double y_min = 0, y_max = 0;
  int material = 0;
};

struct BodySpec {
  std::string name;
  bool polygon = false;
  std::array<double, 4> box{};  // x_min, y_min, x_max, y_max (the polygon's bounding box)
  std::vector<std::array<double, 2>> vertices;
  int material = 0;
  std::vector<Layer> layers;
};

struct BoundarySpec {
  enum class Type { zero_flux, temperature, flux, robin };
  std::string name;
  int body = 0;
  Side side = Side::x_min;
  Type type = Type::zero_flux;
  double T_C = 0.0;           // temperature
  bool dummy_layers = false;  // temperature by fixed dummy layers instead of antisymmetric images
  double q = 0.0;             // flux into the body, W/m^2
  double h_c = 0.0;           // Robin coefficient, W/m^2/K
  double T_env_C = 0.0;       // Robin ambient temperature
};

struct InitialRegion {
  std::array<double, 4> box{};  // x_min, y_min, x_max, y_max
  double T_C = 0.0;
};

struct ProfileSpec {
  std::string name;
  std::array<double, 2> from{}, to{};
  int points = 2;
};

struct ProbeSpec {
  std::string name;
  std::array<double, 2> at{};
  bool follow_particle = false;
};

struct ReferenceSpec {
  // conduction_series | fv_1d | advection_vga | neumann
  std::string type;
  double scale_K = 1.0;
  double length_m = 1.0;      // slab or column length (x from 0)
  double T_boundary_C = 0.0;  // inlet or surface temperature (advection_vga, neumann)
  int cells = 2000;           // fv_1d resolution
};

struct Scene {
  std::string file, dir, name;
  int dimension = 2;
  double dx = 0.0;
  double h_ratio = 1.2;
  std::vector<HeatMaterial> materials;
  std::vector<BodySpec> bodies;
  std::vector<BoundarySpec> boundaries;
  // "periodic": {"axis": "x", "length_m": L}: periodic in x over [x0, x0 + L) (x0 the bodies'
  // left side); 0: not periodic
  double periodic_L = 0.0, periodic_x0 = 0.0;
  // physics
  bool thermal = true;  // heat is solved (false: T stays at its initial field)
  std::shared_ptr<const MechanicalSpec> mechanical;  // set when "mechanical" is in physics
  // set when "mechanical" is joined with "thermal" or "hydraulic" (coupling.hpp)
  std::shared_ptr<const CouplingSpec> coupling;
  bool corrected = true;               // corrected gradient (false: symmetric pair form)
  bool first_order_correction = true;  // the gradient term of eq. 53
  double max_condition = 50.0;
  // thermal.advection: the flux that carries heat (docs/sph-scenes.md); advection is true for
  // prescribed and darcy
  enum class AdvectionFlux { none, prescribed, darcy };
  AdvectionFlux advection_flux = AdvectionFlux::none;
  bool advection = false, seepage_velocity = false;
  std::array<double, 2> q{};
  bool stabilise = false;
  double delta0 = 0.1;
  bool dispersion_correction = false;  // thermal.dispersion_correction (section 3.7)
  bool enthalpy_form = false;  // latent heat: apparent capacity (default) or enthalpy update
  bool free_surface = false;
  double free_surface_T_C = 0.0, free_surface_threshold = 0.84;
  double free_surface_h_W_m2K = 0.0;  // > 0: Robin exchange with T_C instead of holding it
  // initial fields
  double T0_C = 0.0;
  std::vector<InitialRegion> regions;
  // time
  double end_s = 0.0;
  double cfl = 0.1;
  double max_dT_K = 0.0;  // cap on |dT| per explicit step; <= 0: a quarter of the band width
                          // (implicit: a cap on the explicit-rate estimate only if > 0)
  HeatIntegrator integrator = HeatIntegrator::explicit_step;
  double dt_s = 0.0;           // the implicit heat step of rigid scenes (s)
  double newton_tol_K = 1e-6;  // implicit heat: Newton correction at convergence
  LinearSolver heat_linear_solver = LinearSolver::bicgstab_ilu0;  // implicit heat
  HeatScheme scheme = HeatScheme::euler;                          // of the explicit integrator
  double rk3_factor = 1.0;  // SSP-RK3 step as a multiple of the CFL step
  double rtol = 1e-6, atol_K = 1e-8;
  std::vector<double> output_times;
  double probe_interval_s = 0.0;
  double vtu_interval_s = 0.0;  // 0: VTU files at the output times only
  std::vector<ProfileSpec> profiles;
  std::vector<ProbeSpec> probes;
  std::optional<ReferenceSpec> reference;
  std::optional<HydraulicSpec> hydraulic;  // with "hydraulic" in physics
};

// Values that tests, the bench and the command line may force after reading.
struct SceneOverrides {
  std::optional<double> dx, end_s, rtol;
  std::optional<std::string> integrator;
  bool vtu = true;
};

// Reads and validates; throws casmf::InputError naming the file, key and expectation.
Scene load_scene(const std::string& path, const SceneOverrides& o = {});

}  // namespace casmf::sph
