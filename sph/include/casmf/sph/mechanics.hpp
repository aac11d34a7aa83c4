// Mechanics of the SPH solver (docs/sph-model.md sections 7-9): momentum in mass form with
// Monaghan artificial viscosity, Gray-Monaghan artificial stress, global damping and gravity;
// the velocity gradient from the corrected gradient, strain increment and spin, Jaumann rotation
// of sigma*, one constitutive call per particle per step (CASM-F through libcasmf, or linear
// elasticity for verification problems); dummy walls (no-slip, free-slip) and boundary particles
// driven by a prescribed velocity field; leap-frog with the solid CFL step (eq. 63).
//
// The momentum uses the total stress sigma = sigma* - Sr pl I. In a mechanical-only scene pl = 0;
// in a coupled scene (thm.hpp) the time loop writes `pl` (Pa) and the temperatures `T_n`,
// `T_np1` (K) of each mechanical step, and reads `ev_acc` (tr deps accumulated over the
// mechanical sub-steps, divided by the macro step for the pore-water source, then reset). `Sr`
// holds libcasmf's saturation of the last call (elastic: 1).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "casmf/integrate.hpp"
#include "casmf/sph/neighbours.hpp"
#include "casmf/sph/scene.hpp"

namespace casmf::sph {

struct Model;
class CheckpointWriter;
class CheckpointReader;
class SolidMaterial;

// ---- scene keys (the "mechanical" object) ----

struct MechMaterialSpec {
  enum class Type { casmf, elastic, thaw_elastic };
  Type type = Type::elastic;
  std::string file;  // casm-f material file
  std::shared_ptr<const CasmfModel> model;
  double E = 0.0, nu = 0.0;  // elastic
  double alpha_T = 0.0;      // elastic: volumetric thermal expansion, 1/K
  double rho = 2000.0;       // kg/m^3
  // casm-f: false keeps the material point on CASM-F's elastic law (IntegrateOptions::
  // elastic_only) for the whole run (a rock layer that shares the soil's properties)
  bool plastic = true;
  // casm-f initial-state defaults from the material file
  double p0 = NAN, s0 = NAN, e0 = NAN, OCR = NAN;
  // thaw-elastic (docs/thaw-mechanism.md section 13.1): Hooke with E_frozen, nu_frozen while
  // frozen; thawed, the oedometric compressibility mv_thawed (1/Pa) with nu_thawed, the
  // residual effective stress sigma0_thaw (Pa, compression positive) at the transfer, and the
  // cone q <= M p' (M NaN: no strength limit)
  double E_frozen = 0.0, nu_frozen = 0.3, mv_thawed = 0.0, nu_thawed = 0.3;
  double sigma0_thaw = 0.0, M_thawed = NAN;
};

struct MechInitialSpec {                // per body
  double p_star = 0.0;                  // isotropic confinement sigma* = -p* I (Pa)
  double si = 0.0;                      // suction (Pa, prescribed: constant through the run)
  double p0 = NAN, s0 = NAN, e0 = NAN;  // override the material's initial state
  std::array<double, 2> v{};            // initial velocity (m/s)
};

struct WallSpec {
  enum class Type { no_slip, free_slip };
  int body = 0;
  Side side = Side::y_min;
  Type type = Type::no_slip;
  int layers = 3;
};

// Boundary particles around a rectangular body moving with v = v0 + G (x - origin).
struct DrivenSpec {
  int body = 0;
  int layers = 3;
  std::array<double, 2> v0{}, origin{};
  std::array<double, 4> G{};    // dvx/dx, dvx/dy, dvy/dx, dvy/dy (1/s)
  bool initialise_body = true;  // start the body's particles on the same field
  bool whole_body = false;      // the body's own particles are driven too (no ring)
};

struct MechanicalSpec {
  std::vector<MechMaterialSpec> materials;  // by the scene's material index
  std::vector<MechInitialSpec> initial;     // by body index
  std::array<double, 2> gravity{};          // m/s^2
  double alpha_visc = 0.1, beta_visc = 0.0;
  double eps_stress = 0.5;
  double n_stress = 0.0;  // 0: W(0)/W(dx)
  double eta_damping = 0.0;
  // the scene's damping acts only on particles of these materials (by material index); empty:
  // every particle. The gravity-loading stage damps every particle.
  std::vector<std::uint8_t> damped_materials;
  // Gravity-loading stage before t = 0 (paper Fig. 21(b)): damped steps (eta_d = loading_eta)
  // until the kinetic energy falls below loading_ke_tolerance times its largest value, then
  // displacements and velocities are reset to zero; the scene's damping applies afterwards.
  bool gravity_loading = false;
  double loading_eta = 0.1, loading_ke_tolerance = 1e-6;
  long loading_max_steps = 1000000;
  // the stage on the elastic law only (casm-f: IntegrateOptions::elastic_only)
  bool loading_elastic = false;
  // after the stage, casm-f particles of plastic materials take p0* = OCR max(p*, p0_min)
  bool loading_p0_reset = false;
  double loading_OCR = 1.0, loading_p0_min = 0.0;  // -, Pa
  double cfl = 0.1;
  bool jaumann = true;
  double skin_over_dx = 0.3;  // neighbour-list skin; < 0: rebuild every step
  std::vector<WallSpec> walls;
  std::vector<DrivenSpec> driven;
  // A surcharge q (Pa, compression positive) on the top (y_max) of body surcharge_body: three
  // layers of load particles above it that move with the surface particle under them and carry
  // its stress with the vertical total stress replaced by -q and no shear, so the surface sees
  // a complete kernel support with the prescribed traction.
  double surcharge = 0.0;
  int surcharge_body = 0;
};

// ---- fields and kernels ----

enum class MechMode : std::uint8_t { free = 0, driven = 1, no_slip = 2, free_slip = 3, load = 4 };
// Particles with a constitutive update (the others copy the stress of a partner).
inline bool integrated(MechMode m) {
  return m == MechMode::free || m == MechMode::driven;
}

struct MechFields {
  std::vector<MechMode> mode;
  std::vector<std::int32_t> partner;           // wall particles: nearest free particle
  std::vector<std::array<double, 2>> normal;   // wall particles: outward normal of the wall
  std::array<std::vector<double>, 2> v, a, u;  // velocity (half step), acceleration, displacement
  std::vector<double> m, rho;                  // mass (kg per m depth), density
  std::vector<MaterialState> state;            // sigma* and internal variables
  std::vector<double> si;                      // suction (Pa)
  std::vector<double> div_v;                   // tr(grad v_s) of the last step (1/s)
  std::vector<double> ev_acc;  // tr(deps) accumulated since the hydraulic kernel last reset it
  std::vector<double> pl;      // pore pressure (Pa), 0 until the join
  std::vector<double> Sr;      // liquid saturation of the last constitutive call (elastic: 1)
  std::vector<std::uint8_t> status;  // casmf::Status of the last call
  std::vector<std::uint8_t> loaded;  // 1: the surcharge's vertical stress (load, corner walls)
  // Temperatures at both ends of the next step (K), every particle; empty: the suction is the
  // prescribed one of mechanical.initial and there is no thermal strain.
  std::vector<double> T_n, T_np1;
};

struct MechTimers {
  double neighbours = 0, gradient = 0, constitutive = 0, momentum = 0, update = 0;
  long rebuilds = 0, steps = 0;
};

class Mechanics {
 public:
  // Adds the wall and driven particles to m's particles and allocates the fields.
  explicit Mechanics(Model& m);
  ~Mechanics();
  Mechanics(const Mechanics&) = delete;
  Mechanics& operator=(const Mechanics&) = delete;
  double stable_dt() const;  // C_CFL h / c with c^2 = c_max^2 + K_w / rho_min
  // Explicit compressible pore water stiffens the fast (undrained) waves: the P-wave modulus
  // gains K_w = Kl / n (Biot, incompressible grains), set by the coupled loop.
  void set_pore_modulus(double Kw) { Kw_ = Kw; }
  // Undrained split (implicit pore water): every step raises pl of each real particle by
  // -M_i tr(deps), M_i = f/C of the pore-water storage (Pa per unit strain, 0: pl held), so the
  // solid feels its own undrained pore pressure at once and the water solve that follows only
  // lets it flow. Null: pl is held through the steps (explicit water, TPI).
  void set_undrained(const std::vector<double>* moduli) { undrained_ = moduli; }
  void step(double dt);  // one leap-frog step
  // Dynamic relaxation (coupling.quasi_static): damping eta on every particle until
  // end_relaxation() restores the scene's damping.
  // alpha: Cundall's local damping (a force alpha |f| against each velocity component), which
  // damps soft and stiff parts alike, unlike the viscous eta scaled by the stiffest wave speed.
  void begin_relaxation(double eta, double alpha) {
    eta_ = eta;
    damp_all_ = true;
    local_damping_ = alpha;
  }
  void end_relaxation() {
    eta_ = spec_.eta_damping;
    damp_all_ = spec_.damped_materials.empty();
    local_damping_ = 0.0;
  }
  // the fastest free real particle (m/s)
  double max_speed() const;
  // Particle-steps that ended at the apex (status apex) and on a small yield surface (the
  // library's ln P return; docs/casmf-model.md), and the largest void ratio and strain-increment
  // component seen so far (diagnostics of loosening free-surface particles).
  long apex_returns() const { return apex_returns_; }
  long small_surface_returns() const { return small_surface_returns_; }
  double max_void_ratio() const { return max_void_ratio_; }
  double max_strain_increment() const { return max_strain_increment_; }
  const MechFields& fields() const { return F_; }
  MechFields& fields() { return F_; }
  const MechTimers& timers() const { return T_; }
  double kinetic_energy() const;
  // p* (compression positive), q and the xy shear stress of particle i.
  double p_star(std::size_t i) const;
  double q(std::size_t i) const;
  std::size_t n_rows() const;  // particles with a stress (free + driven)
  void rebuild();              // neighbour list now
  // Runs the gravity-loading stage; returns the steps taken (throws if it does not settle).
  long gravity_loading();
  // Particles whose p0* reset put them outside the reference surface (R clipped to 1), and the
  // count reset, at the end of the last gravity-loading stage.
  std::size_t p0_reset_outside() const { return p0_outside_; }
  std::size_t p0_reset_count() const { return p0_reset_; }
  // the body index of every particle (real particles by the polygon or box that holds them)
  const std::vector<int>& body() const { return body_; }
  // the constitutive law of a scene material (mechanics/materials/solid_material.hpp)
  const SolidMaterial& law(int material) const;
  // Walls take the stress, pl, Sr and density of their partners (call after writing pl or the
  // stresses from outside).
  void copy_partner_stress();
  // Everything a step needs (mechanics_checkpoint.cpp); load rebuilds the neighbour list from
  // the positions it was built at, so a restarted run repeats the uninterrupted one bit for bit.
  void save(CheckpointWriter& w) const;
  void load(const CheckpointReader& r);

 private:
  void velocity_gradient_and_stress(double dt);
  void strain_increments(double dt, std::vector<Vec6>& deps, std::vector<double>& spin);
  double update_stress(const std::vector<Vec6>& deps, const std::vector<double>& spin,
                       bool refresh_c);
  void momentum();
  Model& m_;
  const MechanicalSpec& spec_;
  std::vector<std::unique_ptr<SolidMaterial>> laws_;  // by the scene's material index
  MechFields F_;
  MechTimers T_;
  NeighbourList nbr_;
  double radius_ = 0.0, skin_ = 0.0;
  std::array<std::vector<double>, 2> x_built_;
  double c_max_ = 0.0, W_dx_ = 0.0;
  long step_ = 0;
  bool first_ = true;
  const std::vector<double>* undrained_ = nullptr;
  double eta_ = 0.0;            // damping in force
  double local_damping_ = 0.0;  // Cundall's alpha, in dynamic relaxation only
  long apex_returns_ = 0, small_surface_returns_ = 0;
  double max_void_ratio_ = 0.0, max_strain_increment_ = 0.0;
  bool damp_all_ = true;              // the damping acts on every particle (gravity stage)
  bool elastic_stage_ = false;        // casm-f on its elastic law (gravity stage)
  std::vector<std::uint8_t> damped_;  // per particle: the scene's damping acts on it
  std::vector<int> body_;
  std::size_t p0_outside_ = 0, p0_reset_ = 0;
  void reset_p0();
  double Kw_ = 0.0, rho_min_ = INFINITY;
};

struct MechRunResult {
  long steps = 0;
  double wall_s = 0.0, sim_time = 0.0;
  MechTimers timers;
  std::size_t particles = 0;
  long loading_steps = 0;  // gravity-loading stage
  struct ProbeRow {
    double t;
    std::size_t probe;
    double p_star, q, sxy;
  };
  std::vector<ProbeRow> probe_rows;  // every probe record, as probes.csv
};

// Runs a mechanical scene to its end time: probes (probes.csv: t, probe, ux, uy, vx, vy, p_star,
// q, eq_p, sxx, syy, szz, sxy), VTU at the output times, summary.json.
MechRunResult run_mechanical(Model& m, const std::string& out_dir, bool progress);

}  // namespace casmf::sph
