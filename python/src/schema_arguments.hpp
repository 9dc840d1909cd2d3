#pragma once
/// @file The Python arguments of a request schema (dodeca/api/schema.hpp): keyword x_y for field
/// x_y (aliases too), the first fields optionally positional, each value converted to JSON and
/// checked by the schema (errors name the keyword), and a docstring whose signature, defaults and
/// parameter lines come from the schema.

#include <map>
#include <string>
#include <vector>

#include "common.hpp"
#include "dodeca/api/schema.hpp"

namespace dodeca::python {

/// What a function takes besides the schema's fields (files to write, say).
struct OwnArgument {
  std::string name;
  std::string doc;
};

/// Reads `args` (the fields or own arguments named in `positional`, in order) and `kwargs` into
/// `q`, then runs the schema's finish step; keywords in `own` go to `own_values` instead. Raises
/// TypeError for an unknown or repeated keyword or too many positional arguments, as Python does;
/// InputError for a bad value, naming the keyword.
template <class R>
void read_arguments(R& q, const api::Schema<R>& schema, const std::string& function,
                    const std::vector<std::string>& positional, const py::args& args, const py::kwargs& kwargs,
                    const std::vector<OwnArgument>& own, std::map<std::string, py::object>& own_values) {
  if (args.size() > positional.size())
    throw py::type_error(function + "() takes at most " + std::to_string(positional.size() + 1) +
                         " positional arguments (" + std::to_string(args.size() + 1) + " given)");
  std::vector<std::string> given, fields_given;
  auto set = [&](const std::string& name, py::handle value) {
    for (const std::string& g : given)
      if (g == name) throw py::type_error(function + "() got multiple values for argument '" + name + "'");
    given.push_back(name);
    for (const OwnArgument& o : own)
      if (o.name == name) {
        own_values[name] = py::reinterpret_borrow<py::object>(value);
        return;
      }
    const api::Field<R>* f = schema.find(name);
    if (!f) throw py::type_error(function + "() got an unexpected keyword argument '" + name + "'");
    api::set_from_json(f->in(q), f->info, to_json(value, name), name);
    if (!value.is_none()) fields_given.push_back(f->info.name);
  };
  for (std::size_t k = 0; k < args.size(); ++k) set(positional[k], args[k]);
  for (const auto& [key, value] : kwargs) set(py::str(key), value);
  try {
    schema.finished(q, fields_given);
  } catch (const InputError& e) {
    throw InputError(api::respelled(e.what(), api::FrontEnd::kPython));  // name the keyword
  }
}

/// "name(cfg, a='x', b=None, *, c=1.0, ...)" and the parameter lines of the schema's fields and
/// the own arguments; `leading` is what comes before them ("cfg", or "" for none). A field whose
/// default is a rule (default_doc) shows None: leaving it out applies the rule.
template <class R>
std::string schema_docstring(const api::Schema<R>& schema, const std::string& function,
                             const std::vector<std::string>& positional, const std::vector<OwnArgument>& own,
                             const std::string& leading = "cfg") {
  const nlohmann::json d = schema.defaults();
  auto value = [](const nlohmann::json& v) {
    if (v.is_null()) return std::string("None");
    if (v.is_boolean()) return std::string(v.get<bool>() ? "True" : "False");
    if (v.is_string()) return "'" + v.get<std::string>() + "'";
    return v.dump();
  };
  std::string sig = function + "(" + leading, lines = "Parameters:";
  bool star = false, first = leading.empty();
  auto add = [&](const std::string& name, const std::string& def, const std::string& doc) {
    const bool pos = std::find(positional.begin(), positional.end(), name) != positional.end();
    if (!pos && !star) {
      sig += first ? "*" : ", *";
      star = true;
      first = false;
    }
    sig += (first ? "" : ", ") + name + "=" + def;
    first = false;
    lines += "\n  " + name + ": " + doc;
  };
  auto own_doc = [&own](const std::string& name) {
    for (const OwnArgument& o : own)
      if (o.name == name) return &o;
    return static_cast<const OwnArgument*>(nullptr);
  };
  for (const std::string& p : positional) {
    if (const OwnArgument* o = own_doc(p)) {
      add(p, "None", o->doc);
    } else {
      const api::Field<R>* f = schema.find(p);
      add(p, f->info.default_doc.empty() ? value(d[p]) : "None", f->info.doc);
    }
  }
  for (const api::Field<R>& f : schema.fields) {
    const api::FieldInfo& i = f.info;
    if (std::find(positional.begin(), positional.end(), i.name) != positional.end()) continue;
    std::string doc = i.doc;
    if (!i.unit.empty()) doc += " (" + i.unit + ")";
    if (!i.choices.empty()) {
      doc += "; one of";
      for (const std::string& c : i.choices) doc += " " + c;
    } else if (i.range) {
      doc += "; " + api::range_text(*i.range);
    }
    if (!i.default_doc.empty()) doc += "; default " + i.default_doc;
    for (const std::string& a : i.aliases) doc += "; alias " + a;
    add(i.name, i.default_doc.empty() ? value(d[i.name]) : "None", doc);
  }
  for (const OwnArgument& o : own)
    if (std::find(positional.begin(), positional.end(), o.name) == positional.end()) add(o.name, "None", o.doc);
  return sig + ")\n\n" + lines;
}

}  // namespace dodeca::python
