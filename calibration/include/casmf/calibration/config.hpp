// Calibration configs: the starting material, the free parameters, the experiments (measured
// CSV points with declared columns, units and sign, and the test history as driver stages).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace casmf::calibration {

// A free parameter: a numeric material key ("M", "sfcc.ga") or an initial-state value
// ("p0", "s0", "e0").
struct FreeParameter {
  std::string name;
  double lower = 0.0, upper = 0.0;
  double start = 0.0;  // the material's value unless the config gives "start"
  bool log_scale = false;
  bool initial_state = false;  // p0, s0, e0
};

// One measured column: its CSV header, the factor to SI (Pa or -), and its sign.
struct Column {
  std::string header;
  std::string unit;
  double to_si = 1.0;  // multiply the CSV value by this
  bool compression_positive = true;
  bool present = false;
};

struct Experiment {
  std::string name;
  std::string data_file;  // resolved against the config's folder
  bool fit = true;        // "role": "fit" or "predict"
  Column ea, q, ev;       // axial strain, deviatoric stress, volumetric strain
  double weight_q = 1.0, weight_ev = 1.0;
  nlohmann::json initial;   // the driver's `initial` object
  nlohmann::json stages;    // the driver's stages
  int shearing_stage = -1;  // 0-based index into stages (default: the last)
  // Measured points in the model's convention (compression-positive, SI); filled by loading.
  std::vector<double> m_ea, m_q, m_ev;
};

struct SolverOptions {
  int max_iterations = 60;
  int multistart = 0;  // extra Latin-hypercube starts
  unsigned long long seed = 1;
  std::string loss = "none";  // none | huber | cauchy | soft_l1
  double loss_scale = 1.0;
  double fd_step = 1e-6;  // relative step of the finite differences (optimiser space)
  bool central = false;   // central differences (twice the cost)
  int threads = 0;        // 0: hardware concurrency
  int increments = 0;     // > 0: overrides every stage's increments
  // The driver's local error tolerance of sub-increments; 0 (default) integrates one step per
  // increment, which keeps a fit's hundreds of driver runs fast: the data and the model curves
  // of a fit then share the same discretisation.
  double substep_tolerance = 0.0;
  double function_tolerance = 1e-10, parameter_tolerance = 1e-10, gradient_tolerance = 1e-12;
};

struct Config {
  std::string file, name;
  std::string material_file;  // resolved
  nlohmann::json material;    // the starting material object (overrides merged)
  std::vector<FreeParameter> parameters;
  std::vector<Experiment> experiments;
  SolverOptions solver;
  std::vector<std::string> inputs;  // files read (config, material, data)
};

// Loads and validates a config; every error is a casmf::InputError naming file and key.
// `read_data` = false skips the CSV files (the synthetic-data generator writes them).
Config load_config(const std::string& file, bool read_data = true);
Config config_from_json(const nlohmann::json& j, const std::string& file, bool read_data = true);

// Reads an experiment's CSV into m_ea, m_q, m_ev (SI, compression-positive).
void read_experiment_data(Experiment& e, const std::string& config_file);

// The value of a dotted numeric key ("M", "sfcc.ga") in a material object; throws InputError.
double material_value(const nlohmann::json& material, const std::string& key,
                      const std::string& file);

}  // namespace casmf::calibration
