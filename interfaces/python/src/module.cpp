// casmf._casmf: the compiled half of the Python package (docs/python.md).
#include "bindings.hpp"
#include "casmf/io/input_error.hpp"
#include "casmf/io/output.hpp"

namespace casmf::python {
namespace {

// Owned by the module's attributes; handles so that no destructor runs after the interpreter.
py::handle g_input_error, g_parameter_error, g_numerical_error;

py::handle new_exception(const char* name, const char* doc, PyObject* base) {
  return py::handle(PyErr_NewExceptionWithDoc(name, doc, base, nullptr));
}

// Raises `cls(message)` with the given attributes set on the instance.
void raise_with(py::handle cls, const std::string& message, const py::dict& attrs) {
  py::object exc = cls(message);
  for (auto item : attrs) py::setattr(exc, item.first, item.second);
  PyErr_SetObject(cls.ptr(), exc.ptr());
}

}  // namespace

void raise_numerical(const std::string& message, py::object result) {
  py::dict a;
  a["result"] = std::move(result);
  raise_with(g_numerical_error, message, a);
  throw py::error_already_set();
}

void bind_errors(py::module_& m) {
  // Same messages as the command line prints after "bad input: " (exit code 3 there).
  g_input_error = new_exception("casmf.InputError",
                                "Bad input: the message names the file, the key and what was "
                                "expected (units included). Attributes: file, key.",
                                PyExc_ValueError);
  g_parameter_error = new_exception(
      "casmf.ParameterError", "A material parameter or state that breaks a rule. Attribute: key.",
      PyExc_ValueError);
  g_numerical_error = new_exception("casmf.NumericalError",
                                    "A numerical failure (exit code 1 on the command line). "
                                    "Attribute: result, what was computed up to the failure.",
                                    PyExc_RuntimeError);
  if (!g_input_error || !g_parameter_error || !g_numerical_error) throw py::error_already_set();
  // the module owns the one reference of each
  m.add_object("InputError", g_input_error);
  m.add_object("ParameterError", g_parameter_error);
  m.add_object("NumericalError", g_numerical_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::dict a;
      a["file"] = e.file();
      a["key"] = e.key();
      raise_with(g_input_error, e.what(), a);
    } catch (const ParameterError& e) {
      py::dict a;
      a["key"] = e.key();
      raise_with(g_parameter_error, e.what(), a);
    }
  });
}

}  // namespace casmf::python

PYBIND11_MODULE(_casmf, m) {
  namespace cp = casmf::python;
  m.doc() = "CASM-F for freezing and thawing soils: the compiled part of `import casmf`";
  m.attr("__version__") = casmf::casmf_version();
  m.attr("git_commit") = casmf::casmf_git_commit();
  cp::bind_errors(m);
  cp::bind_material(m);
  cp::bind_integrate(m);
  cp::bind_path(m);
  cp::bind_calibrate(m);
}
