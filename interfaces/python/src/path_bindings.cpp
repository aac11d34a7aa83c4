// casmf.run_path: the element driver on a path file or a Python dict (docs/path-files.md), its
// rows as numpy columns under the names of path.csv (docs/python.md, "Stress paths").
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "bindings.hpp"
#include "casmf/driver/output.hpp"
#include "casmf/driver/path.hpp"
#include "casmf/io/json_reader.hpp"

namespace casmf::python {
namespace {

using namespace pybind11::literals;
using driver::PathResult;
using driver::PathSpec;
using driver::Row;

// Row values in the order of driver::csv_columns(), as rows_csv writes them (without rounding).
// Integer columns (stage, step, iters) and status are filled separately.
constexpr int kReal = 30;  // T_C .. eps_zx
void row_values(const Row& w, double* v) {
  int i = 0;
  v[i++] = w.T - kZeroCelsius;
  v[i++] = w.si;
  v[i++] = w.Sr;
  v[i++] = w.state.e;
  v[i++] = w.p_star();
  v[i++] = w.p_net();
  v[i++] = w.q();
  v[i++] = w.ea();
  v[i++] = w.ev();
  v[i++] = w.eq();
  v[i++] = w.ea_stage;
  v[i++] = w.ev_stage;
  v[i++] = w.state.eq_p;
  v[i++] = w.state.p0;
  v[i++] = w.pc;
  v[i++] = w.state.s0;
  v[i++] = w.state.R;
  v[i++] = w.has_u ? w.u_exc : std::nan("");  // empty in path.csv
  for (int k = 0; k < 6; ++k) v[i++] = w.state.sig[k];
  for (int k = 0; k < 6; ++k) v[i++] = w.eps[k];
}

py::dict columns(const std::vector<Row>& rows) {
  const auto& names = driver::csv_columns();
  // stage, step, <kReal reals>, iters, status
  if (names.size() != static_cast<size_t>(kReal + 4) || names[2] != "T_C" ||
      names[kReal + 1] != "eps_zx")
    throw std::logic_error("casmf: path.csv's columns changed; update path_bindings.cpp");
  const auto n = static_cast<py::ssize_t>(rows.size());
  py::array_t<long> stage(n), step(n), iters(n);
  std::vector<py::array_t<double>> real;
  for (int c = 0; c < kReal; ++c) real.emplace_back(n);
  py::list status;
  double v[kReal];
  for (py::ssize_t k = 0; k < n; ++k) {
    const Row& w = rows[k];
    stage.mutable_data()[k] = w.stage;
    step.mutable_data()[k] = w.step;
    iters.mutable_data()[k] = w.iters;
    row_values(w, v);
    for (int c = 0; c < kReal; ++c) real[c].mutable_data()[k] = v[c];
    status.append(w.status);
  }
  py::dict d;
  d[py::str(names[0])] = stage;
  d[py::str(names[1])] = step;
  for (int c = 0; c < kReal; ++c) d[py::str(names[c + 2])] = real[c];
  d[py::str(names[kReal + 2])] = iters;
  d[py::str(names[kReal + 3])] =
      py::module_::import("numpy").attr("array")(status, "dtype"_a = "U");
  return d;
}

// The path spec as `casmf path` reads it; a dict is read as a file named `file`, whose folder
// resolves relative paths. `material`, when given, replaces the path's "material" key.
PathSpec load_spec(const py::object& source, const std::string& file,
                   const std::optional<py::dict>& material) {
  if (py::isinstance<py::str>(source) && !material) return driver::load_path(file);
  nlohmann::json j = py::isinstance<py::str>(source) ? read_json_file(file) : from_python(source);
  if (material) {
    if (!j.is_object()) throw InputError(file, "", "expected a JSON object");
    j["material"] = from_python(*material);
  }
  return driver::path_from_json(j, file);
}

std::string failure_message(const PathResult& r) {
  char b[256];
  std::snprintf(
      b, sizeof b,
      "failure (loss of controllability) in stage %d at si = %.6g Pa (T = %.4f degC), %s",
      r.failure_stage, r.failure_si, r.failure_T - kZeroCelsius,
      r.failure_is_error ? "not expected by the path file" : "expected (on_failure: stop)");
  return std::string(b) + ": " + r.failure_reason;
}

py::dict run(const py::object& source, const std::string& file,
             const std::optional<py::dict>& material, const std::string& integrator, int increments,
             double substep_tolerance, const std::string& out, bool plots,
             const std::vector<std::string>& argv, bool raise_on_failure) {
  driver::RunOptions opt;
  if (integrator == "explicit")
    opt.integrator = driver::Integrator::explicit_reference;
  else if (integrator != "implicit")
    throw py::value_error("casmf: integrator must be \"implicit\" or \"explicit\", got \"" +
                          integrator + "\"");
  if (increments < 0) throw py::value_error("casmf: increments must be >= 0 (0: the file's)");
  opt.increments_override = increments;
  opt.substep_tolerance = substep_tolerance;
  const PathSpec spec = load_spec(source, file, material);  // all validation before any output
  PathResult r;
  nlohmann::json summary;
  {
    py::gil_scoped_release release;
    r = driver::run_path(spec, opt);
    summary = out.empty() ? driver::summary_json(spec, r)
                          : driver::write_path_outputs(spec, r, out, "path", argv, plots);
  }
  py::dict d;
  d["columns"] = columns(r.rows);
  d["summary"] = to_python(summary);
  d["failed"] = r.failed;
  d["failure_is_error"] = r.failure_is_error;
  d["failure_message"] = r.failed ? failure_message(r) : std::string();
  if (r.failed && r.failure_is_error && raise_on_failure)
    raise_numerical(spec.file + ": " + failure_message(r), d);
  return d;
}

}  // namespace

void bind_path(py::module_& m) {
  m.def("_run_path", &run, "source"_a, "file"_a, "material"_a, "integrator"_a, "increments"_a,
        "substep_tolerance"_a, "out"_a, "plots"_a, "argv"_a, "raise_on_failure"_a);
  m.attr("PATH_COLUMNS") = py::cast(driver::csv_columns());
}

}  // namespace casmf::python
