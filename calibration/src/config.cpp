#include "casmf/calibration/config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "casmf/driver/path.hpp"
#include "casmf/io/json_reader.hpp"
#include "casmf/io/material.hpp"

namespace casmf::calibration {

namespace fs = std::filesystem;

namespace {

std::string resolve(const std::string& config_file, const std::string& rel) {
  const fs::path p(rel);
  if (p.is_absolute()) return p.string();
  return (fs::path(config_file).parent_path() / p).lexically_normal().string();
}

bool is_initial_state_key(const std::string& k) {
  return k == "p0" || k == "s0" || k == "e0";
}

// The JSON node at a dotted key, or nullptr.
const nlohmann::json* find_dotted(const nlohmann::json& j, const std::string& key) {
  const nlohmann::json* node = &j;
  std::stringstream ss(key);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (!node->is_object() || !node->contains(part)) return nullptr;
    node = &node->at(part);
  }
  return node;
}

Column read_column(const JsonReader& cols, const std::string& quantity, bool required) {
  Column c;
  if (!cols.has(quantity)) {
    if (required)
      cols.fail(quantity,
                "missing: an object {\"column\": CSV header, \"unit\": ..., \"sign\": "
                "\"compression_positive\" or \"tension_positive\"}");
    return c;
  }
  const JsonReader r = cols.object(quantity);
  r.only({"column", "unit", "sign"});
  c.present = true;
  c.header = r.string("column", "the CSV column header");
  const bool stress = quantity == "deviatoric_stress";
  if (!r.has("unit"))
    r.fail("unit", stress ? "units not given: expected \"Pa\", \"kPa\" or \"MPa\""
                          : "units not given: expected \"percent\" or \"fraction\"");
  c.unit = r.string("unit", "a unit");
  if (stress) {
    if (c.unit == "Pa")
      c.to_si = 1.0;
    else if (c.unit == "kPa")
      c.to_si = 1e3;
    else if (c.unit == "MPa")
      c.to_si = 1e6;
    else
      r.fail("unit", "expected \"Pa\", \"kPa\" or \"MPa\", got \"" + c.unit + "\"");
  } else {
    if (c.unit == "percent")
      c.to_si = 1e-2;
    else if (c.unit == "fraction")
      c.to_si = 1.0;
    else
      r.fail("unit", "expected \"percent\" or \"fraction\", got \"" + c.unit + "\"");
  }
  if (!r.has("sign"))
    r.fail("sign",
           "sign convention not given: expected \"compression_positive\" or "
           "\"tension_positive\"");
  c.compression_positive = r.choice("sign", {"compression_positive", "tension_positive"}) == 0;
  return c;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r\"");
    const auto e = cell.find_last_not_of(" \t\r\"");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return out;
}

}  // namespace

double material_value(const nlohmann::json& material, const std::string& key,
                      const std::string& file) {
  const nlohmann::json* n = find_dotted(material, key);
  if (!n)
    throw InputError(file, key,
                     "unknown parameter: not a key of the material (nor p0, s0, e0 of the initial "
                     "state)");
  if (!n->is_number())
    throw InputError(file, key, "not a numeric material parameter (only numbers can be fitted)");
  return n->get<double>();
}

void read_experiment_data(Experiment& e, const std::string& config_file) {
  std::ifstream in(e.data_file);
  if (!in)
    throw InputError(config_file, "experiments." + e.name + ".data",
                     "data file '" + e.data_file + "' not found or unreadable");
  std::string line;
  std::vector<std::string> header;
  long lineno = 0;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line[line.find_first_not_of(" \t")] == '#') continue;
    const auto cells = split_csv_line(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    if (cells.size() != header.size())
      throw InputError(e.data_file, "line " + std::to_string(lineno),
                       "expected " + std::to_string(header.size()) + " cells, got " +
                           std::to_string(cells.size()));
    std::vector<double> v(cells.size(), std::nan(""));
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (cells[i].empty()) continue;
      try {
        std::size_t used = 0;
        v[i] = std::stod(cells[i], &used);
        if (used != cells[i].size()) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        v[i] = std::nan("");
      }
    }
    rows.push_back(v);
  }
  if (header.empty())
    throw InputError(e.data_file, "", "empty data file (expected a header line and points)");
  auto index_of = [&](const Column& c, const std::string& quantity) -> int {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == c.header) return static_cast<int>(i);
    std::string have;
    for (const auto& h : header) have += (have.empty() ? "" : ", ") + h;
    throw InputError(
        config_file, "experiments." + e.name + ".columns." + quantity + ".column",
        "column '" + c.header + "' not found in " + e.data_file + " (columns: " + have + ")");
  };
  const int ia = index_of(e.ea, "axial_strain");
  const int iq = index_of(e.q, "deviatoric_stress");
  const int iv = e.ev.present ? index_of(e.ev, "volumetric_strain") : -1;
  e.m_ea.clear();
  e.m_q.clear();
  e.m_ev.clear();
  for (const auto& v : rows) {
    const double a = v[ia], q = v[iq], ev = iv >= 0 ? v[iv] : 0.0;
    if (!std::isfinite(a) || !std::isfinite(q) || !std::isfinite(ev)) continue;  // gaps
    e.m_ea.push_back(a * e.ea.to_si * (e.ea.compression_positive ? 1.0 : -1.0));
    e.m_q.push_back(q * e.q.to_si * (e.q.compression_positive ? 1.0 : -1.0));
    e.m_ev.push_back(ev * e.ev.to_si * (e.ev.compression_positive ? 1.0 : -1.0));
  }
  if (e.m_ea.size() < 2) throw InputError(e.data_file, "", "fewer than 2 complete measured points");
  for (double a : e.m_ea)
    if (a < 0.0)
      throw InputError(config_file, "experiments." + e.name + ".columns.axial_strain.sign",
                       "negative axial strain in " + e.data_file +
                           " after the declared sign (shearing strains are compression-positive)");
}

Config load_config(const std::string& file, bool read_data) {
  return config_from_json(read_json_file(file), file, read_data);
}

namespace {

// The material (a file or an inline object) with its overrides, validated.
void read_config_material(const JsonReader& top, const nlohmann::json& j, const std::string& file,
                          Config& c) {
  if (!top.has("material")) top.fail("material", "missing (a material file path or an object)");
  const auto& mj = j.at("material");
  if (mj.is_string()) {
    c.material_file = resolve(file, mj.get<std::string>());
    if (!fs::exists(c.material_file))
      top.fail("material", "material file '" + c.material_file + "' not found");
    c.material = read_json_file(c.material_file);
    c.inputs.push_back(c.material_file);
  } else if (mj.is_object()) {
    c.material = mj;
  } else {
    top.fail("material", "expected a file path (string) or an inline material object");
  }
  if (top.has("material_overrides")) {
    const auto& o = j.at("material_overrides");
    if (!o.is_object()) top.fail("material_overrides", "expected a JSON object");
    c.material.merge_patch(o);
  }
  try {
    (void)material_from_json(c.material, file + " (material)");
  } catch (const InputError& e) {
    throw InputError(file, "material", std::string("material does not validate: ") + e.what());
  }
}

// The free parameter parameters[i]: a material key (or p0, s0, e0), bounds, scale and start.
FreeParameter read_parameter(const nlohmann::json& pj, std::size_t i, const std::string& file,
                             const Config& c) {
  const JsonReader r(pj, file, "parameters[" + std::to_string(i) + "]");
  if (!pj.is_object()) r.fail("", "expected an object {name, lower, upper}");
  r.only({"name", "lower", "upper", "start", "scale"});
  FreeParameter p;
  p.name = r.string("name", "a parameter name (a material key or p0, s0, e0)");
  for (const auto& q : c.parameters)
    if (q.name == p.name) r.fail("name", "parameter '" + p.name + "' given twice");
  p.initial_state = is_initial_state_key(p.name);
  double fallback = std::nan("");
  if (p.initial_state) {
    const nlohmann::json* n = find_dotted(c.material, "initial_state." + p.name);
    if (n && n->is_number()) fallback = n->get<double>();
  } else {
    try {
      fallback = material_value(c.material, p.name, file);
    } catch (const InputError& e) {
      r.fail("name", "'" + p.name + "': " + std::string(e.what()).substr(file.size() + 2));
    }
  }
  p.lower = r.number("lower", "the lower bound");
  p.upper = r.number("upper", "the upper bound");
  if (!(p.lower < p.upper))
    r.fail("lower", "lower bound " + std::to_string(p.lower) + " is not below the upper bound " +
                        std::to_string(p.upper));
  p.log_scale = r.choice("scale", {"linear", "log"}, "linear") == 1;
  if (p.log_scale && !(p.lower > 0.0))
    r.fail("lower", "a log-scaled parameter needs a positive lower bound");
  if (r.has("start")) {
    p.start = r.number("start", "the starting value");
  } else {
    if (!std::isfinite(fallback))
      r.fail("start", "missing, and the material's initial_state has no " + p.name);
    p.start = fallback;
  }
  if (!(p.start >= p.lower && p.start <= p.upper))
    r.fail("start", "start " + std::to_string(p.start) + " is outside [" + std::to_string(p.lower) +
                        ", " + std::to_string(p.upper) + "]");
  return p;
}

// The optional `solver` object over the defaults of SolverOptions.
void read_solver(const JsonReader& top, Config& c) {
  if (!top.has("solver")) return;
  const JsonReader s = top.object("solver");
  s.only({"max_iterations", "multistart", "seed", "loss", "loss_scale", "fd_step", "central",
          "threads", "increments", "substep_tolerance", "function_tolerance", "parameter_tolerance",
          "gradient_tolerance"});
  SolverOptions& o = c.solver;
  o.max_iterations = s.integer("max_iterations", "an iteration limit", o.max_iterations);
  o.multistart = s.integer("multistart", "a number of extra starts", o.multistart);
  o.seed = static_cast<unsigned long long>(s.integer("seed", "a seed", 1));
  o.loss = s.string("loss", "none, huber, cauchy or soft_l1", o.loss);
  if (o.loss != "none" && o.loss != "huber" && o.loss != "cauchy" && o.loss != "soft_l1")
    s.fail("loss", "expected none, huber, cauchy or soft_l1, got \"" + o.loss + "\"");
  o.loss_scale = s.number("loss_scale", "the loss scale (normalised residual)", o.loss_scale);
  o.fd_step = s.number("fd_step", "the relative finite-difference step", o.fd_step);
  o.central = s.boolean("central", o.central);
  o.threads = s.integer("threads", "a thread count", o.threads);
  o.increments = s.integer("increments", "increments per stage", o.increments);
  o.substep_tolerance = s.number("substep_tolerance", "the driver's sub-increment tolerance (-)",
                                 o.substep_tolerance);
  if (!(o.substep_tolerance >= 0.0 && o.substep_tolerance < 0.1))
    s.fail("substep_tolerance", "expected 0 <= tolerance < 0.1 (0: one step per increment)");
  o.function_tolerance = s.number("function_tolerance", "a tolerance", o.function_tolerance);
  o.parameter_tolerance = s.number("parameter_tolerance", "a tolerance", o.parameter_tolerance);
  o.gradient_tolerance = s.number("gradient_tolerance", "a tolerance", o.gradient_tolerance);
  if (o.max_iterations < 0) s.fail("max_iterations", "expected >= 0");
  if (o.multistart < 0) s.fail("multistart", "expected >= 0");
  if (!(o.fd_step > 0.0 && o.fd_step < 0.1)) s.fail("fd_step", "expected in (0, 0.1)");
  if (!(o.loss_scale > 0.0)) s.fail("loss_scale", "expected > 0");
  if (o.threads < 0) s.fail("threads", "expected >= 0");
  if (o.increments < 0) s.fail("increments", "expected >= 0");
}

// The experiment's columns and the weights of its q and ev residuals.
void read_columns_and_weights(const JsonReader& r, Experiment& e) {
  if (!r.has("columns"))
    r.fail("columns", "missing: axial_strain, deviatoric_stress (and volumetric_strain)");
  const JsonReader cols = r.object("columns");
  cols.only({"axial_strain", "deviatoric_stress", "volumetric_strain"});
  e.ea = read_column(cols, "axial_strain", true);
  e.q = read_column(cols, "deviatoric_stress", true);
  e.ev = read_column(cols, "volumetric_strain", false);
  if (r.has("weights")) {
    const JsonReader w = r.object("weights");
    w.only({"q", "ev"});
    e.weight_q = w.number("q", "the weight of the q residuals", 1.0);
    e.weight_ev = w.number("ev", "the weight of the ev residuals", e.ev.present ? 1.0 : 0.0);
    if (e.weight_q < 0.0) w.fail("q", "expected a weight >= 0");
    if (e.weight_ev < 0.0) w.fail("ev", "expected a weight >= 0");
    if (e.weight_ev > 0.0 && !e.ev.present)
      w.fail("ev", "an ev weight needs columns.volumetric_strain");
  }
  if (!e.ev.present) e.weight_ev = 0.0;
}

// The experiment's initial state and stages (the test history), through the driver's own
// validation with the free initial-state parameters at their starts.
void read_history(const JsonReader& r, const nlohmann::json& ej, const std::string& file,
                  const std::string& pre, const Config& c, Experiment& e) {
  if (!r.has("initial")) r.fail("initial", "missing (the driver's initial state)");
  if (!r.has("stages")) r.fail("stages", "missing (the test history as driver stages)");
  e.initial = ej.at("initial");
  e.stages = ej.at("stages");
  if (!e.stages.is_array() || e.stages.empty()) r.fail("stages", "expected a non-empty array");
  e.shearing_stage =
      r.integer("shearing_stage", "a 0-based stage index", static_cast<int>(e.stages.size()) - 1);
  if (e.shearing_stage < 0 || e.shearing_stage >= static_cast<int>(e.stages.size()))
    r.fail("shearing_stage", "expected an index into stages");
  for (const auto& p : c.parameters) {
    if (!p.initial_state || !e.initial.is_object()) continue;
    if (e.initial.contains(p.name) || (p.name == "p0" && e.initial.contains("OCR")))
      r.fail("initial." + p.name, "the free parameter " + p.name +
                                      " must come from the material's initial_state, not be "
                                      "set in the experiment");
  }
  // the stages and initial state through the driver's own validation
  nlohmann::json path = {{"material", c.material}, {"initial", e.initial}, {"stages", e.stages}};
  for (const auto& p : c.parameters)
    if (p.initial_state) path["material"]["initial_state"][p.name] = p.start;
  try {
    (void)driver::path_from_json(path, file + " " + pre);
  } catch (const InputError& err) {
    throw InputError(file, pre, std::string("test history does not validate: ") + err.what());
  }
}

// The experiment experiments[i]: name, data file, role, columns, weights and test history.
Experiment read_experiment(const nlohmann::json& ej, std::size_t i, const std::string& file,
                           const Config& c) {
  const std::string pre = "experiments[" + std::to_string(i) + "]";
  const JsonReader r(ej, file, pre);
  if (!ej.is_object()) r.fail("", "expected an object");
  r.only({"name", "data", "role", "columns", "weights", "initial", "stages", "shearing_stage",
          "description"});
  Experiment e;
  e.name = r.string("name", "a name", "experiment " + std::to_string(i + 1));
  for (const auto& o : c.experiments)
    if (o.name == e.name) r.fail("name", "experiment name '" + e.name + "' given twice");
  e.data_file = resolve(file, r.string("data", "a CSV file of measured points"));
  e.fit = r.choice("role", {"fit", "predict"}) == 0;
  read_columns_and_weights(r, e);
  read_history(r, ej, file, pre, c, e);
  return e;
}

}  // namespace

Config config_from_json(const nlohmann::json& j, const std::string& file, bool read_data) {
  Config c;
  c.file = file;
  c.inputs.push_back(file);
  const JsonReader top(j, file);
  top.only({"name", "description", "material", "material_overrides", "parameters", "experiments",
            "solver"});
  c.name = top.string("name", "a name", fs::path(file).stem().string());
  read_config_material(top, j, file, c);
  if (!top.has("parameters")) top.fail("parameters", "missing (an array of free parameters)");
  const auto& pj = j.at("parameters");
  if (!pj.is_array() || pj.empty())
    top.fail("parameters", "expected a non-empty array of {name, lower, upper}");
  for (std::size_t i = 0; i < pj.size(); ++i)
    c.parameters.push_back(read_parameter(pj[i], i, file, c));
  read_solver(top, c);
  if (!top.has("experiments")) top.fail("experiments", "missing (an array of experiments)");
  const auto& ej = j.at("experiments");
  if (!ej.is_array() || ej.empty()) top.fail("experiments", "expected a non-empty array");
  bool any_fit = false;
  for (std::size_t i = 0; i < ej.size(); ++i) {
    Experiment e = read_experiment(ej[i], i, file, c);
    any_fit = any_fit || e.fit;
    if (read_data) {
      read_experiment_data(e, file);
      c.inputs.push_back(e.data_file);
    }
    c.experiments.push_back(std::move(e));
  }
  if (!any_fit) top.fail("experiments", "no experiment has role \"fit\"");
  return c;
}

}  // namespace casmf::calibration
