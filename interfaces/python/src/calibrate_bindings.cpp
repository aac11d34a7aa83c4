// casmf.calibrate: parameter fitting against triaxial tests (calibration/, Ceres) from a config
// file or a Python dict, with the fitted values, their uncertainty and every experiment's
// measured and model curves as numpy arrays (docs/python.md, "Calibration").
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "casmf/calibration/calibrate.hpp"
#include "casmf/io/json_reader.hpp"

namespace casmf::python {
namespace {

using calibration::Config;
using calibration::FitResult;
using calibration::Model;
using calibration::Simulation;

py::array_t<double> array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<double> matrix(const Eigen::MatrixXd& m) {
  py::array_t<double> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto o = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) o(i, j) = m(i, j);
  return a;
}

py::dict experiment(const Model& m, const Simulation& s, int k) {
  const calibration::Experiment& e = m.config().experiments[k];
  const calibration::Rmse r = calibration::rmse(m, s, k);
  py::dict d;
  d["name"] = e.name;
  d["role"] = e.fit ? "fit" : "predict";
  d["data"] = e.data_file;
  // measured points (SI, compression-positive) and the model at the same axial strains
  d["measured"] = py::dict(py::arg("ea") = array(e.m_ea), py::arg("q") = array(e.m_q),
                           py::arg("ev") = array(e.m_ev));
  d["model_at_measured"] = py::dict(py::arg("q") = array(s.q_at), py::arg("ev") = array(s.ev_at));
  // the model's curve of the shearing stage
  d["model"] =
      py::dict(py::arg("ea") = array(s.ea), py::arg("q") = array(s.q), py::arg("ev") = array(s.ev));
  d["model_ok"] = s.ok;
  d["message"] = s.message;
  d["rmse_q_Pa"] = r.q;
  d["rmse_q_rel"] = r.q_rel;
  d["rmse_ev"] = r.ev;
  d["rmse_ev_rel"] = r.ev_rel;
  return d;
}

py::dict calibrate(const py::object& source, const std::string& file, bool quiet,
                   const std::string& out, bool plots, const std::vector<std::string>& argv) {
  // all validation (config, material, data files) before any fitting or output
  const Config c = py::isinstance<py::str>(source)
                       ? calibration::load_config(file)
                       : calibration::config_from_json(from_python(source), file);
  const Model m(c);
  FitResult f;
  std::vector<Simulation> sims(c.experiments.size());
  nlohmann::json material, summary;
  {
    py::gil_scoped_release release;
    f = calibration::fit(m, quiet);
    calibration::parallel_for(static_cast<int>(sims.size()), m.threads(),
                              [&](int k) { sims[k] = m.simulate(f.x, k); });
    material = material_to_json(material_from_json(m.material_json(f.x), c.file + " (calibrated)"));
    if (!out.empty()) summary = calibration::write_outputs(m, f, out, argv, plots);
  }
  py::dict d;
  py::list names;
  for (const auto& p : c.parameters) names.append(p.name);
  d["names"] = names;
  d["x"] = array(f.x);
  d["x_start"] = array(f.x_start);
  d["standard_error"] = array(f.se);
  d["correlation"] = matrix(f.correlation);
  d["cost"] = f.cost;
  d["sigma2"] = f.sigma2;
  d["condition"] = f.condition;
  d["iterations"] = f.iterations;
  d["starts"] = f.starts;
  d["best_start"] = f.best_start;
  d["start_costs"] = array(f.start_costs);
  d["evaluations"] = f.evaluations;
  d["simulations"] = f.simulations;
  d["seconds"] = f.seconds;
  d["usable"] = f.usable;
  d["termination"] = f.termination;
  d["material"] = to_python(material);
  py::list exps;
  for (std::size_t k = 0; k < sims.size(); ++k)
    exps.append(experiment(m, sims[k], static_cast<int>(k)));
  d["experiments"] = exps;
  d["summary"] = out.empty() ? py::object(py::none()) : to_python(summary);
  if (!f.usable)
    raise_numerical(c.file + ": the solver returned no usable solution: " + f.termination, d);
  return d;
}

}  // namespace

void bind_calibrate(py::module_& m) {
  m.def("_calibrate", &calibrate, py::arg("source"), py::arg("file"), py::arg("quiet"),
        py::arg("out"), py::arg("plots"), py::arg("argv"));
}

}  // namespace casmf::python
