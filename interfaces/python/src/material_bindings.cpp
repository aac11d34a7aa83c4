// casmf._casmf._Material: a material file parsed and validated by libcasmf's JSON layer
// (docs/material-files.md), with the model built from it and its state helpers.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "bindings.hpp"
#include "state_layout.hpp"

namespace casmf::python {

std::shared_ptr<MaterialHandle> make_material(const nlohmann::json& j, const std::string& file) {
  auto h = std::make_shared<MaterialHandle>();
  h->material = material_from_json(j, file);
  h->model = std::make_shared<const CasmfModel>(h->material.params);
  return h;
}

namespace {

using Handle = std::shared_ptr<MaterialHandle>;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Vec6 vec6(const Array& a, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != 6) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i)
      shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error(std::string("casmf: ") + what + " must have shape (6,), got " + shape +
                          (a.ndim() == 1 ? ",)" : ")"));
  }
  Vec6 v;
  for (int i = 0; i < 6; ++i) {
    v[i] = a.at(i);
    if (!std::isfinite(v[i]))
      throw py::value_error(std::string("casmf: ") + what + "[" + std::to_string(i) +
                            "] is not finite");
  }
  return v;
}

py::object opt(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::object(py::none());
}

py::array_t<double> state_array(const MaterialState& s) {
  py::array_t<double> out(kStateSize);
  state_to(s, out.mutable_data());
  return out;
}

}  // namespace

void bind_material(py::module_& m) {
  py::class_<MaterialHandle, Handle>(m, "_Material",
                                     "A validated material (use casmf.Material, which wraps it)")
      .def_property_readonly("name", [](const MaterialHandle& h) { return h.material.name; })
      .def_property_readonly("source", [](const MaterialHandle& h) { return h.material.source; })
      .def_property_readonly("file", [](const MaterialHandle& h) { return h.material.file; })
      .def("json", [](const MaterialHandle& h) { return to_python(h.material.json); })
      .def("initial_defaults",
           [](const MaterialHandle& h) {
             const InitialStateDefaults& d = h.material.initial;
             py::dict o;
             o["p0"] = opt(d.p0);
             o["s0"] = opt(d.s0);
             o["e0"] = opt(d.e0);
             o["OCR"] = opt(d.OCR);
             return o;
           })
      .def("suction", [](const MaterialHandle& h, double T) { return h.model->suction(T); })
      .def("temperature", [](const MaterialHandle& h,
                             double si) { return h.material.params.sfcc.cc.temperature(si); })
      .def("saturation", [](const MaterialHandle& h, double si) { return h.model->saturation(si); })
      .def("pc", [](const MaterialHandle& h, double p0, double si) { return h.model->pc(p0, si); })
      .def("ratio_through",
           [](const MaterialHandle& h, const Array& sig, double p0, double si) {
             return h.model->ratio_through(vec6(sig, "stress"), p0, si);
           })
      .def("initial_state", [](const MaterialHandle& h, const Array& sig, double p0, double s0,
                               double e, double si) {
        return state_array(h.model->initial_state(vec6(sig, "stress"), p0, s0, e, si));
      });

  m.def(
      "_load_material",
      [](const std::string& path) { return make_material(read_json_file(path), path); },
      py::arg("path"));
  m.def(
      "_material_from_dict",
      [](const py::dict& d, const std::string& file) {
        return make_material(from_python(d), file);
      },
      py::arg("material"), py::arg("file"));
  m.attr("STATE_FIELDS") = [] {
    py::tuple t(kStateSize);
    for (int i = 0; i < kStateSize; ++i) t[i] = py::str(kStateFields[i]);
    return t;
  }();
}

}  // namespace casmf::python
