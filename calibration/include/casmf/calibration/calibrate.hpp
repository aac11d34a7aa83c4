// Fitting CASM-F parameters to measured triaxial curves: residuals from driver runs, bounded
// nonlinear least squares (Ceres), standard errors and correlations at the optimum.
#pragma once
#include <Eigen/Dense>
#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "casmf/calibration/config.hpp"

namespace casmf::calibration {

// The model's shearing-stage curve of one experiment and its values at the measured strains.
struct Simulation {
  bool ok = false;
  std::string message;              // why it failed
  std::vector<double> ea, q, ev;    // shearing stage: ea_stage, q, ev_stage (SI, comp. +)
  std::vector<double> q_at, ev_at;  // at the measured axial strains (NaN where not reached)
  double seconds = 0.0;
};

// The residual of a point the model cannot give (failed run, NaN, strain not reached), in the
// normalised units of the residuals (a good fit has residuals of order 1e-2).
inline constexpr double kFailurePenalty = 10.0;

class Model {
 public:
  explicit Model(Config c);
  const Config& config() const { return cfg_; }
  int size() const { return static_cast<int>(cfg_.parameters.size()); }
  std::vector<double> start() const;

  // The material object and the path object of experiment k at physical values x.
  nlohmann::json material_json(const std::vector<double>& x) const;
  nlohmann::json path_json(const std::vector<double>& x, int k,
                           const nlohmann::json& material) const;
  // Runs experiment k; never throws for a numerical or parameter failure (ok = false).
  Simulation simulate(const std::vector<double>& x, int k) const;

  int residual_count(int k) const;
  int residual_count(const std::vector<int>& which) const;
  // Normalised residuals (measured - model) of experiment k from a simulation.
  void residuals(const Simulation& s, int k, double* r) const;
  // All residuals of the experiments `which` at x, the experiments run in parallel; false
  // when some simulation failed (the residuals then hold the penalty there).
  bool residuals(const std::vector<double>& x, const std::vector<int>& which, double* r) const;

  // Optimiser space: log(x) for log-scaled parameters, x / reference otherwise.
  std::vector<double> to_u(const std::vector<double>& x) const;
  std::vector<double> to_x(const std::vector<double>& u) const;
  double dx_du(int i, double x) const;

  int threads() const { return threads_; }
  long simulations() const { return sims_.load(); }
  // Test hook: when set and true at x, the simulation is treated as failed.
  std::function<bool(const std::vector<double>&)> inject_failure;

 private:
  Config cfg_;
  std::vector<double> ref_;
  int threads_ = 1;
  mutable std::atomic<long> sims_{0};
};

// Runs fn(i) for i in [0, n) on up to `threads` threads.
void parallel_for(int n, int threads, const std::function<void(int)>& fn);

struct FitResult {
  std::vector<double> x, x_start;  // physical values at the optimum and the best start
  std::vector<double> se;          // standard errors (physical units)
  Eigen::MatrixXd correlation;
  double cost = 0.0;       // 1/2 sum r^2 over the fitted experiments
  double sigma2 = 0.0;     // residual variance 2 cost / (m - n)
  double condition = 0.0;  // of J^T J scaled to unit diagonal
  int iterations = 0, starts = 1, best_start = 0;
  long evaluations = 0, simulations = 0;
  double seconds = 0.0;
  bool usable = false;  // Ceres returned a usable solution
  std::string termination;
  std::vector<double> start_costs;  // final cost from each start
};

// Fits the experiments with role "fit"; progress lines on stderr unless quiet.
FitResult fit(const Model& m, bool quiet = false);
// Standard errors and correlations of the fitted experiments at x (fills those fields).
void uncertainty(const Model& m, const std::vector<double>& x, FitResult& f);
// Root-mean-square error of q (Pa) and ev (-) of experiment k against its measurements.
struct Rmse {
  double q = 0.0, ev = 0.0, q_rel = 0.0, ev_rel = 0.0;
  bool ok = false;
};
Rmse rmse(const Model& m, const Simulation& s, int k);

// Writes the synthetic measurements of every experiment (model at the material's own values,
// multiplicative Gaussian noise of relative size `noise`, seeded) into `dir`, in each
// experiment's declared columns, units and sign, at `points` equally spaced axial strains.
std::vector<std::string> make_synthetic(const Model& m, const std::string& dir, double noise,
                                        unsigned long long seed, int points);

// All outputs of a calibration under `dir`: calibrated.json, calibrated_path.json, fit.csv,
// model_curves.csv, report.md, summary.json, PNG figures (when plots).
nlohmann::json write_outputs(const Model& m, const FitResult& f, const std::string& dir,
                             const std::vector<std::string>& argv, bool plots);

}  // namespace casmf::calibration
