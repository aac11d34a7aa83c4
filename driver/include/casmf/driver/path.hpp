// The single-element stress-path driver: path files, stages, mixed stress/strain control.
// The driver controls the NET stress sigma_n and the temperature; the model works on the
// solid-phase stress sigma* = sigma_n - Sr si I (docs/path-files.md, spec section 3).
#pragma once
#include <array>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "casmf/integrate.hpp"
#include "casmf/io/material.hpp"

namespace casmf::driver {

enum class StageType {
  temperature,
  isotropic,
  pq,
  triaxial_drained,
  triaxial_undrained,
  oedometric,
  simple_shear,
  mixed
};
const char* stage_type_name(StageType t);

enum class Mode { stress, strain };
struct ComponentControl {
  Mode mode = Mode::stress;
  double value = 0.0;  // net stress target (Pa) or strain increment of the stage (tension +)
};

// Default of the path/stage key `substep_tolerance`.
inline constexpr double kDefaultSubstepTolerance = 1e-3;

struct Stage {
  StageType type = StageType::temperature;
  std::string name;
  int increments = 0;
  bool has_T = false;  // to_C or to_si given
  double T_end = 0.0;  // K
  // Targets (compression-positive amounts, Pa or -), those the stage type uses.
  bool has_p = false, has_q = false, has_axial_strain = false, has_axial_stress = false;
  double p = 0.0, q = 0.0, axial_strain = 0.0, axial_stress = 0.0, shear_strain = 0.0;
  std::array<ComponentControl, 6> control{};  // for `mixed`
  std::map<std::string, double> stop_when;    // quantity -> bound
  bool stop_on_failure = false;               // "on_failure": "stop"
  double tolerance = 1e-10;                   // relative tolerance of the stress controls
  // Local error tolerance of the automatic sub-increments (step doubling, docs/path-files.md);
  // 0 switches them off (one step per increment unless a step fails).
  double substep_tolerance = kDefaultSubstepTolerance;
};

struct PathSpec {
  std::string file;  // the path file (for messages)
  Material material;
  Vec6 sig_star0 = Vec6::Zero();  // initial solid-phase stress
  double T0 = kZeroCelsius;       // K
  double p0 = 0.0, s0 = 0.0, e0 = 1.0;
  std::vector<Stage> stages;
  std::vector<std::string> inputs;  // files read (path file, material file)
};

// Loads and validates a path file; throws casmf::InputError naming file, stage and key.
PathSpec load_path(const std::string& file);
PathSpec path_from_json(const nlohmann::json& j, const std::string& file);

// One row of path.csv.
struct Row {
  int stage = 0;
  long step = 0;
  double T = 0.0, si = 0.0, Sr = 1.0;
  MaterialState state;
  Vec6 eps = Vec6::Zero();
  double ea_stage = 0.0, ev_stage = 0.0, pc = 0.0;
  bool has_u = false;
  double u_exc = 0.0;
  int iters = 0;
  std::string status;
  double p_net() const;
  double p_star() const { return mean_pressure(state.sig); }
  double q() const { return deviatoric_q(state.sig); }
  double ea() const { return -eps[2]; }
  double ev() const { return volumetric_strain(eps); }
  double eq() const { return deviatoric_strain(eps); }
};

struct StageOutcome {
  int index = 0;  // 1-based
  std::string type, name;
  long first_step = 0, last_step = 0;
  std::string end = "completed";  // completed | stop_when | failed | not_run
  std::string message;
};

struct PathResult {
  std::vector<Row> rows;
  std::vector<StageOutcome> stages;
  bool failed = false;            // a stage could not meet its controls
  bool failure_is_error = false;  // the failing stage did not declare on_failure: stop
  int failure_stage = 0;
  double failure_si = 0.0, failure_T = 0.0, failure_ea = 0.0, failure_eq = 0.0;
  double failure_t = 0.0;  // fraction of the failing stage reached (pseudo-time of the stage)
  std::string failure_reason;
  long newton_iterations = 0;
  long sub_increments = 0;  // accepted sub-increments over the path (>= the increments)
  long step_attempts = 0;   // calls of the step integrator's Newton solve (incl. error estimates)
  double seconds = 0.0;
};

// The step integrator used by the runner: implicit return mapping (default) or the explicit
// reference (its Jacobian for mixed control then comes from the implicit tangent).
enum class Integrator { implicit, explicit_reference };
struct RunOptions {
  Integrator integrator = Integrator::implicit;
  double explicit_tolerance = 1e-8;
  int increments_override = 0;       // > 0: every stage uses this many increments
  int max_halvings = 12;             // sub-increments down to 2^-12 of an increment
  double singular_tolerance = 1e-6;  // controllability lost: det K_SS / det K_SS,el < -tol
  double substep_tolerance = -1.0;   // >= 0: overrides every stage's substep_tolerance (0: off)
};
PathResult run_path(const PathSpec& spec, const RunOptions& opt = {});
// One outcome per stage, each "not_run" until the stage runs.
std::vector<StageOutcome> not_run_outcomes(const PathSpec& spec);

// Stage controls at the start of a stage (shared with the CVODE reference).
struct StagePlan {
  std::array<Mode, 6> mode{};
  Vec6 start = Vec6::Zero();  // net stress (stress comps) or strain (strain comps) at t = 0
  Vec6 delta = Vec6::Zero();  // change over the stage
  double T_start = 0.0, T_end = 0.0;
  bool undrained = false;
  int n_stress() const;
};
StagePlan plan_stage(const Stage& st, const Vec6& sig_net, const Vec6& eps, double T);

// Net stress of a solid-phase stress at suction si and saturation Sr.
inline Vec6 net_from_star(const Vec6& sig, double Sr, double si) {
  return sig + Sr * si * identity6();
}

// CSV text of path.csv and the columns it holds.
std::string rows_csv(const std::vector<Row>& rows);
const std::vector<std::string>& csv_columns();
nlohmann::json summary_json(const PathSpec& spec, const PathResult& r);

}  // namespace casmf::driver
