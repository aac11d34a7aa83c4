// The pieces of the casmf Python extension (docs/python.md). Each bind_* adds its functions and
// classes to the module; the Python package casmf/__init__.py wraps them.
#pragma once
#include <pybind11/pybind11.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "casmf/integrate.hpp"
#include "casmf/io/material.hpp"

namespace casmf::python {

namespace py = pybind11;

// A material as the module holds it: the parsed file and the model built from it. Immutable;
// a change of parameter makes a new one (material_bindings.cpp).
struct MaterialHandle {
  Material material;
  std::shared_ptr<const CasmfModel> model;
};
std::shared_ptr<MaterialHandle> make_material(const nlohmann::json& j, const std::string& file);

// JSON values to Python objects (dict, list, float, int, str, bool, None) and back.
py::object to_python(const nlohmann::json& j);
nlohmann::json from_python(py::handle h);

// Exception classes: casmf.InputError (file, key), casmf.ParameterError (key),
// casmf.NumericalError; registered once by bind_errors.
void bind_errors(py::module_& m);
[[noreturn]] void raise_numerical(const std::string& message, py::object result);

void bind_material(py::module_& m);
void bind_integrate(py::module_& m);
void bind_path(py::module_& m);
void bind_calibrate(py::module_& m);

}  // namespace casmf::python
