// JSON values to Python objects and back, so that material files, path files and calibration
// configs can be given as Python dicts and come back as dicts.
#include <pybind11/pytypes.h>

#include "bindings.hpp"

namespace casmf::python {

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
    case nlohmann::json::value_t::discarded:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(to_python(v));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return d;
    }
    case nlohmann::json::value_t::binary:
      break;
  }
  throw py::type_error("casmf: a JSON value of an unsupported type (binary)");
}

nlohmann::json from_python(py::handle h) {
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::int_>(h)) return h.cast<long long>();
  if (py::isinstance<py::float_>(h)) return h.cast<double>();
  if (py::isinstance<py::str>(h)) return h.cast<std::string>();
  if (py::isinstance<py::dict>(h)) {
    nlohmann::json o = nlohmann::json::object();
    for (auto item : h.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        throw py::type_error("casmf: dictionary keys must be strings, got " +
                             py::repr(item.first).cast<std::string>());
      o[item.first.cast<std::string>()] = from_python(item.second);
    }
    return o;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    nlohmann::json a = nlohmann::json::array();
    for (auto v : h) a.push_back(from_python(v));
    return a;
  }
  // numpy scalars and arrays: through their Python equivalents
  if (py::hasattr(h, "tolist")) return from_python(h.attr("tolist")());
  throw py::type_error("casmf: cannot express " + py::repr(h).cast<std::string>() +
                       " in JSON (expected dict, list, number, string, bool or None)");
}

}  // namespace casmf::python
