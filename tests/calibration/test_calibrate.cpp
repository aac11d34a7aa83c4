// casmf calibrate: recovery of known parameters, bounds, failures inside the fit, bad configs,
// round trip of the calibrated file through the driver.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "casmf/calibration/calibrate.hpp"
#include "casmf/driver/path.hpp"
#include "casmf/io/input_error.hpp"
#include "casmf/io/json_reader.hpp"

namespace fs = std::filesystem;
using namespace casmf;
using namespace casmf::calibration;

namespace {

constexpr int kIncrements = 30;  // per stage, to keep the suite fast

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("casmf_test_calibration_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The synthetic Table 2 config with data in `dir`, all four temperatures fitted unless
// `fit_only` names one, `increments` per stage.
nlohmann::json base_config(const fs::path& dir, const std::string& fit_only = "") {
  nlohmann::json j =
      read_json_file(std::string(CASMF_DATA_DIR) + "/calibration/table2_synthetic.json");
  j["material"] = std::string(CASMF_DATA_DIR) + "/params/table2.json";
  for (auto& e : j["experiments"]) {
    e["data"] = (dir / fs::path(e["data"].get<std::string>()).filename()).string();
    e["role"] = fit_only.empty() || e["name"] == fit_only ? "fit" : "predict";
  }
  j["solver"]["increments"] = kIncrements;
  j["solver"]["threads"] = 2;
  return j;
}

// Noise-free synthetic data of the config's material in dir.
void make_data(const nlohmann::json& j, const fs::path& dir, double noise = 0.0) {
  const Config c = config_from_json(j, (dir / "config.json").string(), false);
  make_synthetic(Model(c), dir.string(), noise, 7, 25);
}

double truth(const std::string& k) {
  const nlohmann::json m = read_json_file(std::string(CASMF_DATA_DIR) + "/params/table2.json");
  return k == "p0" ? m["initial_state"]["p0"].get<double>() : m[k].get<double>();
}

}  // namespace

TEST(Calibrate, RecoversTable2FromAllFourTemperaturesNoiseFree) {
  const fs::path dir = scratch("recovery");
  nlohmann::json j = base_config(dir);
  make_data(j, dir);
  const Config c = config_from_json(j, (dir / "config.json").string());
  ASSERT_EQ(c.parameters.size(), 6u);  // M, kt, R0, r, beta, p0
  const Model m(c);
  for (const auto& p : c.parameters)  // the start really is 30 % off
    EXPECT_NEAR(std::abs(p.start / truth(p.name) - 1.0), 0.3, 1e-9) << p.name;
  const FitResult f = fit(m, true);
  ASSERT_TRUE(f.usable) << f.termination;
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const std::string& k = c.parameters[i].name;
    EXPECT_LT(std::abs(f.x[i] / truth(k) - 1.0), 5e-3) << k << " fitted " << f.x[i];
  }
  EXPECT_LT(f.cost, 1e-10);
}

TEST(Calibrate, BoundsAreRespectedAndLogParametersStayPositive) {
  const fs::path dir = scratch("bounds");
  nlohmann::json j = base_config(dir, "-1 degC");
  make_data(j, dir);
  // the truth M = 1.5 lies outside [1.6, 2.0]: the fit must end on the bound, not beyond it
  for (auto& p : j["parameters"])
    if (p["name"] == "M") {
      p["lower"] = 1.6;
      p["upper"] = 2.0;
      p["start"] = 1.9;
    }
  j["solver"]["multistart"] = 3;
  j["solver"]["max_iterations"] = 15;
  const Config c = config_from_json(j, (dir / "config.json").string());
  Model m(c);
  std::atomic<long> outside{0};
  m.inject_failure = [&](const std::vector<double>& x) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const auto& p = c.parameters[i];
      if (x[i] < p.lower || x[i] > p.upper || (p.log_scale && !(x[i] > 0))) ++outside;
    }
    return false;
  };
  const FitResult f = fit(m, true);
  EXPECT_EQ(outside.load(), 0) << "a simulation was run outside the bounds";
  EXPECT_EQ(f.starts, 4);
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    EXPECT_GE(f.x[i], c.parameters[i].lower) << c.parameters[i].name;
    EXPECT_LE(f.x[i], c.parameters[i].upper) << c.parameters[i].name;
    if (c.parameters[i].log_scale) {
      EXPECT_GT(f.x[i], 0.0);
    }
    if (c.parameters[i].name == "M") {
      EXPECT_NEAR(f.x[i], 1.6, 1e-6);
    }
  }
}

TEST(Calibrate, FailedSimulationsAreLargeFiniteResidualsNotCrashes) {
  const fs::path dir = scratch("failure");
  nlohmann::json j = base_config(dir, "-5 degC");
  make_data(j, dir);
  // a parameter value the material rejects (nu >= 0.5) is a failed simulation
  j["parameters"] =
      nlohmann::json::array({{{"name", "M"}, {"lower", 0.8}, {"upper", 2.5}, {"start", 1.2}},
                             {{"name", "nu"}, {"lower", 0.2}, {"upper", 0.7}, {"start", 0.31}}});
  const Config c = config_from_json(j, (dir / "config.json").string());
  Model m(c);
  int k = 0;
  while (!c.experiments[k].fit) ++k;
  const Simulation bad = m.simulate({1.5, 0.6}, k);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.message.find("nu"), std::string::npos) << bad.message;
  std::vector<double> r(m.residual_count(k));
  m.residuals(bad, k, r.data());
  for (double v : r) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GT(v, 0.0);
  }
  // driver failures during the fit: the 3rd to 6th simulations fail; the fit goes on
  std::atomic<int> count{0}, failed{0};
  m.inject_failure = [&](const std::vector<double>&) {
    const int n = ++count;
    const bool f = n >= 3 && n <= 6;
    if (f) ++failed;
    return f;
  };
  const FitResult f = fit(m, true);
  EXPECT_GE(failed.load(), 4);
  ASSERT_TRUE(f.usable) << f.termination;
  EXPECT_LT(std::abs(f.x[0] / 1.5 - 1.0), 5e-3) << "M " << f.x[0];
  EXPECT_LT(std::abs(f.x[1] / 0.31 - 1.0), 5e-3) << "nu " << f.x[1];
}

namespace {
// Runs `casmf calibrate` on a config and returns the exit code; the message in `msg`.
int run_cli(const nlohmann::json& j, const fs::path& dir, const std::string& name,
            std::string& msg) {
  const fs::path cfg = dir / (name + ".json");
  std::ofstream(cfg) << j.dump(2);
  const fs::path out = dir / ("out_" + name);
  const fs::path log = dir / (name + ".log");
  const std::string cmd = std::string(CASMF_BIN_DIR) + "/casmf calibrate " + cfg.string() +
                          " --out " + out.string() + " --no-plots > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  msg = ss.str();
  EXPECT_FALSE(fs::exists(out)) << name << ": output written for a bad config";
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST(Calibrate, BadConfigsGiveClearMessagesAndNoOutput) {
  const fs::path dir = scratch("bad");
  const nlohmann::json good = base_config(dir, "-1 degC");
  make_data(good, dir);
  struct Case {
    std::string name, expect;
    std::function<void(nlohmann::json&)> edit;
  };
  const std::vector<Case> cases = {
      {"missing_data", "not found",
       [](nlohmann::json& j) { j["experiments"][0]["data"] = "/nonexistent/none.csv"; }},
      {"unknown_parameter", "unknown parameter",
       [](nlohmann::json& j) { j["parameters"][0]["name"] = "Mcs"; }},
      {"lower_above_upper", "not below the upper bound",
       [](nlohmann::json& j) {
         j["parameters"][0]["lower"] = 2.0;
         j["parameters"][0]["upper"] = 1.0;
       }},
      {"column_not_found", "column 'q_GPa' not found",
       [](nlohmann::json& j) {
         j["experiments"][0]["columns"]["deviatoric_stress"]["column"] = "q_GPa";
       }},
      {"columns_missing", "deviatoric_stress: missing",
       [](nlohmann::json& j) { j["experiments"][0]["columns"].erase("deviatoric_stress"); }},
      {"units_not_given", "units not given",
       [](nlohmann::json& j) { j["experiments"][0]["columns"]["axial_strain"].erase("unit"); }},
      {"bad_unit", "expected \"Pa\", \"kPa\" or \"MPa\"",
       [](nlohmann::json& j) {
         j["experiments"][0]["columns"]["deviatoric_stress"]["unit"] = "psi";
       }},
  };
  for (const auto& k : cases) {
    nlohmann::json j = good;
    k.edit(j);
    try {
      (void)config_from_json(j, (dir / (k.name + ".json")).string());
      ADD_FAILURE() << k.name << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(k.expect), std::string::npos)
          << k.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(k.name == "missing_data" ? "none.csv" : ".json"),
                std::string::npos)
          << k.name << ": the message names no file: " << e.what();
    }
    std::string msg;
    EXPECT_EQ(run_cli(j, dir, k.name, msg), 3) << k.name << ": " << msg;
    EXPECT_NE(msg.find(k.expect), std::string::npos) << k.name << ": " << msg;
  }
}

TEST(Calibrate, CalibratedFileRoundTripsThroughCasmfPath) {
  const fs::path dir = scratch("roundtrip");
  nlohmann::json j = base_config(dir, "-2 degC");
  make_data(j, dir, 0.02);
  j["solver"]["max_iterations"] = 10;
  const Config c = config_from_json(j, (dir / "config.json").string());
  const Model m(c);
  const FitResult f = fit(m, true);
  const fs::path out = dir / "out";
  write_outputs(m, f, out.string(), {"test"}, false);
  for (const char* name : {"calibrated.json", "calibrated_path.json", "fit.csv", "report.md",
                           "summary.json", "model_curves.csv"})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  // the calibrated material holds the fitted values, p0 in its initial_state
  const driver::PathSpec spec = driver::load_path((out / "calibrated_path.json").string());
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const std::string& k = c.parameters[i].name;
    const double v = k == "p0"   ? spec.p0
                     : k == "M"  ? spec.material.params.M
                     : k == "kt" ? spec.material.params.kt
                     : k == "R0" ? spec.material.params.R0
                     : k == "r"  ? spec.material.params.r
                                 : spec.material.params.beta;
    EXPECT_DOUBLE_EQ(v, f.x[i]) << k;
  }
  // the driver on the calibrated path reproduces the model of the fit
  driver::RunOptions o;
  o.increments_override = kIncrements;
  const driver::PathResult r = driver::run_path(spec, o);
  ASSERT_FALSE(r.failed);
  int k = 0;
  while (!c.experiments[k].fit) ++k;
  const Simulation s = m.simulate(f.x, k);
  EXPECT_NEAR(r.rows.back().q(), s.q.back(), 1e-9 * std::abs(s.q.back()));
  // and the command accepts it
  const std::string cmd = std::string(CASMF_BIN_DIR) + "/casmf path " +
                          (out / "calibrated_path.json").string() + " --out " +
                          (dir / "path_out").string() + " --no-plots > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "path_out" / "path.csv"));
}
