#include "common.hpp"

#include <pybind11_json/pybind11_json.hpp>

#include "dodeca/status.hpp"

namespace dodeca::python {

nlohmann::json to_json(py::handle value, const std::string& path) {
  if (py::isinstance<py::dict>(value)) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(value)) {
      const std::string key = py::str(k);
      out[key] = to_json(v, path + "." + key);
    }
    return out;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::json out = nlohmann::json::array();
    std::size_t i = 0;
    for (const py::handle v : value) out.push_back(to_json(v, path + "[" + std::to_string(i++) + "]"));
    return out;
  }
  if (!py::isinstance<py::str>(value) && py::hasattr(value, "tolist"))
    return to_json(value.attr("tolist")(), path);  // numpy arrays and scalars
  try {
    return pyjson::to_json(value);
  } catch (const std::runtime_error&) {
    throw InputError(path + ": expected a JSON value (dict, list, str, number, bool or None), got " +
                     std::string(py::repr(value)));
  }
}

py::object from_json(const nlohmann::json& j) { return pyjson::from_json(j); }

py::object json_at(const nlohmann::json& j, const std::vector<std::string>& keys) {
  const nlohmann::json* p = &j;
  for (const std::string& k : keys) {
    if (!p->is_object() || !p->contains(k)) return py::none();
    p = &(*p)[k];
  }
  return from_json(*p);
}

std::string paragraphs(std::initializer_list<std::string> parts) {
  std::string out;
  for (const std::string& p : parts) {
    if (p.empty()) continue;
    out += (out.empty() ? "" : "\n\n") + p;
  }
  return out;
}

std::string parameters(std::initializer_list<std::pair<std::string, std::string>> entries) {
  std::string out = "Parameters:";
  for (const auto& [name, doc] : entries) {
    out += "\n  " + name + ": ";
    for (char ch : doc) out += ch == '\n' ? std::string("\n      ") : std::string(1, ch);
  }
  return out;
}

}  // namespace dodeca::python
