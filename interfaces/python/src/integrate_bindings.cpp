// One constitutive step (casmf::CasmfModel::integrate) with numpy in and out, and the same over
// many material points in one call with the GIL released (docs/python.md, "Integration").
#include <pybind11/numpy.h>

#include <cmath>
#include <string>

#include "bindings.hpp"
#include "state_layout.hpp"

namespace casmf::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string shape_of(const Array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// Checks that `a` has shape (n, cols) (or (cols,) when n < 0) and finite entries.
void check(const Array& a, py::ssize_t n, py::ssize_t cols, const char* what) {
  const bool ok = n < 0 ? (a.ndim() == 1 && a.shape(0) == cols)
                        : (cols == 0 ? (a.ndim() == 1 && a.shape(0) == n)
                                     : (a.ndim() == 2 && a.shape(0) == n && a.shape(1) == cols));
  if (!ok) {
    std::string want =
        n < 0 ? "(" + std::to_string(cols) + ",)"
              : (cols == 0 ? "(" + std::to_string(n) + ",)"
                           : "(" + std::to_string(n) + ", " + std::to_string(cols) + ")");
    throw py::value_error(std::string("casmf: ") + what + " must have shape " + want + ", got " +
                          shape_of(a));
  }
  const double* d = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(d[i]))
      throw py::value_error(std::string("casmf: ") + what + " has a non-finite entry (flat index " +
                            std::to_string(i) + ")");
}

struct Options {
  IntegrateOptions opt;
  bool prescribed = false;
};

Options make_options(bool tangent, double tolerance, int max_iterations, int max_substep_level,
                     bool elastic_only) {
  Options o;
  if (!(tolerance > 0.0)) throw py::value_error("casmf: tolerance must be > 0");
  if (max_iterations < 1) throw py::value_error("casmf: max_iterations must be >= 1");
  if (max_substep_level < 0) throw py::value_error("casmf: max_substep_level must be >= 0");
  o.opt.tangent = tangent;
  o.opt.tolerance = tolerance;
  o.opt.max_iterations = max_iterations;
  o.opt.max_substep_level = max_substep_level;
  o.opt.elastic_only = elastic_only;
  return o;
}

StepInput step_input(const double* deps, double T_n, double T_np1, bool prescribed, double si_n,
                     double si_np1) {
  StepInput in;
  for (int i = 0; i < 6; ++i) in.deps[i] = deps[i];
  in.T_n = T_n;
  in.T_np1 = T_np1;
  in.prescribed_suction = prescribed;
  in.si_n = si_n;
  in.si_np1 = si_np1;
  return in;
}

template <class M>
py::array_t<double> matrix(const M& a) {
  py::array_t<double> out({static_cast<py::ssize_t>(a.rows()), static_cast<py::ssize_t>(a.cols())});
  auto o = out.mutable_unchecked<2>();
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) o(i, j) = a(i, j);
  return out;
}

py::array_t<double> vector(const Vec6& v) {
  py::array_t<double> out(6);
  for (int i = 0; i < 6; ++i) out.mutable_data()[i] = v[i];
  return out;
}

py::dict one_step(const MaterialHandle& h, const Array& state, const Array& deps, double T_n,
                  double T_np1, bool prescribed, double si_n, double si_np1, bool tangent,
                  double tolerance, int max_iterations, int max_substep_level, bool elastic_only) {
  check(state, -1, kStateSize, "state");
  check(deps, -1, 6, "deps");
  const Options o =
      make_options(tangent, tolerance, max_iterations, max_substep_level, elastic_only);
  const MaterialState n = state_from(state.data());
  const StepInput in = step_input(deps.data(), T_n, T_np1, prescribed, si_n, si_np1);
  StepResult r;
  {
    py::gil_scoped_release release;
    r = h.model->integrate(n, in, o.opt);
  }
  py::array_t<double> s(kStateSize);
  state_to(r.state, s.mutable_data());
  py::dict d;
  d["stress"] = vector(r.state.sig);
  d["state"] = s;
  d["tangent"] = matrix(r.tangent);
  d["dsig_dT"] = vector(r.dsig_dT);
  d["dsig_dsi"] = vector(r.dsig_dsi);
  d["si"] = r.si;
  d["Sr"] = r.Sr;
  d["pc"] = r.pc;
  d["si_active"] = r.si_active;
  d["status"] = std::string(status_name(r.status));
  d["iterations"] = r.iterations;
  d["substeps"] = r.substeps;
  d["step_factor"] = r.step_factor;
  return d;
}

// Many points: row k of states/deps with temperatures T_n[k], T_np1[k] (and suctions when
// prescribed). Status codes are indices into casmf.STATUS_NAMES.
py::dict batch(const MaterialHandle& h, const Array& states, const Array& deps, const Array& T_n,
               const Array& T_np1, bool prescribed, const Array& si_n, const Array& si_np1,
               bool tangent, double tolerance, int max_iterations, int max_substep_level,
               bool elastic_only) {
  if (states.ndim() != 2)
    throw py::value_error("casmf: states must have shape (N, 13), got " + shape_of(states));
  const py::ssize_t n = states.shape(0);
  check(states, n, kStateSize, "states");
  check(deps, n, 6, "deps");
  check(T_n, n, 0, "T_n");
  check(T_np1, n, 0, "T_np1");
  if (prescribed) {
    check(si_n, n, 0, "si_n");
    check(si_np1, n, 0, "si_np1");
  }
  const Options o =
      make_options(tangent, tolerance, max_iterations, max_substep_level, elastic_only);
  py::array_t<double> out_state({n, static_cast<py::ssize_t>(kStateSize)});
  py::array_t<double> out_tangent({n, py::ssize_t(6), py::ssize_t(6)});
  py::array_t<double> out_factor(n), out_si(n), out_Sr(n);
  py::array_t<int> out_status(n), out_iters(n), out_substeps(n);
  {
    py::gil_scoped_release release;
    const double *S = states.data(), *D = deps.data(), *Ta = T_n.data(), *Tb = T_np1.data();
    const double* sa = prescribed ? si_n.data() : nullptr;
    const double* sb = prescribed ? si_np1.data() : nullptr;
    double *os = out_state.mutable_data(), *ot = out_tangent.mutable_data();
    for (py::ssize_t k = 0; k < n; ++k) {
      const MaterialState s = state_from(S + kStateSize * k);
      const StepInput in =
          step_input(D + 6 * k, Ta[k], Tb[k], prescribed, sa ? sa[k] : 0.0, sb ? sb[k] : 0.0);
      const StepResult r = h.model->integrate(s, in, o.opt);
      state_to(r.state, os + kStateSize * k);
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) ot[36 * k + 6 * i + j] = r.tangent(i, j);
      out_factor.mutable_data()[k] = r.step_factor;
      out_si.mutable_data()[k] = r.si;
      out_Sr.mutable_data()[k] = r.Sr;
      out_status.mutable_data()[k] = static_cast<int>(r.status);
      out_iters.mutable_data()[k] = r.iterations;
      out_substeps.mutable_data()[k] = r.substeps;
    }
  }
  py::dict d;
  d["state"] = out_state;
  d["tangent"] = out_tangent;
  d["step_factor"] = out_factor;
  d["si"] = out_si;
  d["Sr"] = out_Sr;
  d["status"] = out_status;
  d["iterations"] = out_iters;
  d["substeps"] = out_substeps;
  return d;
}

}  // namespace

void bind_integrate(py::module_& m) {
  m.def("_integrate", &one_step, py::arg("material"), py::arg("state"), py::arg("deps"),
        py::arg("T_n"), py::arg("T_np1"), py::arg("prescribed"), py::arg("si_n"), py::arg("si_np1"),
        py::arg("tangent"), py::arg("tolerance"), py::arg("max_iterations"),
        py::arg("max_substep_level"), py::arg("elastic_only"));
  m.def("_integrate_batch", &batch, py::arg("material"), py::arg("states"), py::arg("deps"),
        py::arg("T_n"), py::arg("T_np1"), py::arg("prescribed"), py::arg("si_n"), py::arg("si_np1"),
        py::arg("tangent"), py::arg("tolerance"), py::arg("max_iterations"),
        py::arg("max_substep_level"), py::arg("elastic_only"));
  py::tuple names(5);
  for (int i = 0; i < 5; ++i) names[i] = py::str(status_name(static_cast<Status>(i)));
  m.attr("STATUS_NAMES") = names;
}

}  // namespace casmf::python
