#pragma once
/// @file One schema per request: every computation option of a verb, written once, with its name,
/// member, unit, default, allowed range and one-line doc. The front ends are generated from it:
/// the CLI's options (apps/dodeca/schema_options.hpp), the Python keyword arguments and their
/// docstrings, the HTTP JSON reader, and the option tables of docs/cli.md (a test keeps them current).
///
/// Spelling: a field `x_y` is `--x-y` on the command line and `x_y` as a Python keyword and an HTTP
/// key. Older spellings are kept as aliases. The default is the value the request struct's
/// initializer gives the member, so it is written in one place. Errors name what the user typed:
/// the flag in the CLI, the keyword in Python, the key over HTTP.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "dodeca/api/limits.hpp"
#include "dodeca/optimize/scoring.hpp"
#include "dodeca/status.hpp"
#include "dodeca/types.hpp"

namespace dodeca::api {

/// Who reads a request: decides how a field is spelled in messages.
enum class FrontEnd { kCli, kPython, kHttp };

/// A pointer to one value of a request, of one of the kinds a field can hold.
/// Authority bounds are "AXIS=VALUE" items: a list on every front end, a repeatable or
/// comma-separated option in the CLI, and an {axis: value} object in JSON as well.
using AuthorityBounds = std::vector<optimize::MinAuthority>;
using ValuePtr = std::variant<bool*, int*, long long*, std::uint64_t*, double*, std::string*, std::optional<double>*,
                              std::optional<Vector3>*, std::optional<VectorX>*, std::optional<Matrix6>*,
                              AuthorityBounds*>;

/// What a field is, whatever request it belongs to.
struct FieldInfo {
  std::string name;                  ///< snake_case: the Python keyword and the HTTP key
  std::string unit;                  ///< "s", "N", "kg", ... ("" for counts and names)
  std::string doc;                   ///< one line
  std::optional<Limit> range;        ///< numeric range (limits.hpp), checked on every front end
  std::vector<std::string> choices;  ///< the allowed strings of a name field (empty: any string)
  std::vector<std::string> aliases;  ///< older snake_case spellings, accepted on every front end
  std::string default_doc;           ///< the default in words where the member's value does not say it
};

/// `--x-y` of `x_y`.
[[nodiscard]] std::string cli_flag(const std::string& name);
/// The field as `front_end` spells it: "--x-y" or "x_y".
[[nodiscard]] std::string spelled(const FieldInfo& f, FrontEnd front_end);

/// The library names an option as the CLI spells it ("--failed-rotor: must be in [0, 3], got 7");
/// for Python and HTTP a message that starts with a flag is respelled with the keyword
/// ("failed_rotor: ..."). Other messages are returned as they are.
[[nodiscard]] std::string respelled(const std::string& message, FrontEnd front_end);

/// Sets the value from JSON (HTTP bodies, Python arguments). Type, finiteness, integrality,
/// choice and range are checked; a null empties an optional and leaves any other field at its
/// default. A vector takes a list of numbers; a 6 × 6 matrix 36 entries (row-major, or nested rows)
/// or its 6 diagonal entries. @throws InputError naming `spelling`.
void set_from_json(const ValuePtr& value, const FieldInfo& f, const nlohmann::json& v, const std::string& spelling);
/// Sets the value from command-line text ("3", "1,0.5,0", "step"), with the same checks.
void set_from_text(const ValuePtr& value, const FieldInfo& f, const std::string& text, const std::string& spelling);
/// The value as JSON (null for an empty optional).
[[nodiscard]] nlohmann::json value_json(const ValuePtr& value);
/// "FLOAT", "INT", "NAME", "X,Y,Z" or "" (a flag): the placeholder of the CLI's help.
[[nodiscard]] std::string value_placeholder(const ValuePtr& value);
/// The default as the docs and the CLI's help write it: default_doc if set, else the value
/// (numbers as plain(), with the unit; "none" for an empty optional).
[[nodiscard]] std::string default_text(const FieldInfo& f, const nlohmann::json& value);
/// True for a yes/no field (a CLI flag).
[[nodiscard]] bool is_flag(const ValuePtr& value);
/// True for a list of items (a repeatable CLI option).
[[nodiscard]] bool is_list(const ValuePtr& value);
/// "AXIS=VALUE" (axis thrust_3d, torque_3d, fx … tz; value ≥ 0 in N or N m) of the field spelled
/// `spelling`. @throws InputError naming `spelling` and the item.
[[nodiscard]] optimize::MinAuthority parse_authority_bound(const std::string& kv, const std::string& spelling);

/// A field of request R: what it is, and which member of R holds it.
template <class R>
struct Field {
  using Member = std::variant<bool R::*, int R::*, long long R::*, std::uint64_t R::*, double R::*, std::string R::*,
                              std::optional<double> R::*, std::optional<Vector3> R::*, std::optional<VectorX> R::*,
                              std::optional<Matrix6> R::*, AuthorityBounds R::*>;
  FieldInfo info;
  Member member;
  [[nodiscard]] ValuePtr in(R& r) const {
    return std::visit([&r](auto m) -> ValuePtr { return &(r.*m); }, member);
  }
};

/// Every computation option of one verb's request.
template <class R>
struct Schema {
  std::string verb;
  std::vector<Field<R>> fields;
  /// Run by every front end after its fields are read, with the names of those given (a null or
  /// None is not given): for a default that depends on whether another field was given, and for
  /// checks across fields. Messages name fields as the CLI spells them (respelled() by the others).
  std::function<void(R&, const std::vector<std::string>& given)> finish;

  /// finish(r, given) if the schema has one.
  void finished(R& r, const std::vector<std::string>& given) const {
    if (finish) finish(r, given);
  }

  /// The field named `name` or one of its aliases, or nullptr.
  [[nodiscard]] const Field<R>* find(const std::string& name) const {
    for (const Field<R>& f : fields) {
      if (f.info.name == name) return &f;
      for (const std::string& a : f.info.aliases)
        if (a == name) return &f;
    }
    return nullptr;
  }
  /// The default of each field, as JSON: the values of a default-constructed request.
  [[nodiscard]] nlohmann::json defaults() const {
    R r{};
    nlohmann::json out = nlohmann::json::object();
    for (const Field<R>& f : fields) out[f.info.name] = value_json(f.in(r));
    return out;
  }
};

/// Reads the keys of `body` that are fields of `schema` into `r`; `other_keys` are the front end's
/// own keys (left to it). @throws InputError for an unknown key (listing the known ones) and for a
/// bad value (naming the key as `front_end` spells it).
template <class R>
void read_json_object(R& r, const Schema<R>& schema, const nlohmann::json& body, FrontEnd front_end,
                      const std::vector<std::string>& other_keys = {}) {
  if (!body.is_object()) throw InputError(schema.verb + ": expected a JSON object, got " + std::string(body.type_name()));
  std::vector<std::string> given;
  for (const auto& [key, value] : body.items()) {
    if (const Field<R>* f = schema.find(key)) {
      set_from_json(f->in(r), f->info, value, front_end == FrontEnd::kCli ? cli_flag(key) : key);
      if (!value.is_null()) given.push_back(f->info.name);
      continue;
    }
    bool other = false;
    for (const std::string& k : other_keys) other = other || k == key;
    if (other) continue;
    std::string list;
    for (const std::string& k : other_keys) list += (list.empty() ? "" : ", ") + k;
    for (const Field<R>& f : schema.fields) list += (list.empty() ? "" : ", ") + f.info.name;
    throw InputError(key + ": unknown key (expected " + list + ")");
  }
  schema.finished(r, given);  // its messages are respelled where the front end reports errors
}

/// The markdown table of a schema for docs/cli.md: option, Python / HTTP name, default, range, meaning.
template <class R>
[[nodiscard]] std::string options_table(const Schema<R>& schema) {
  std::string t = "| option | Python, HTTP | default | allowed | meaning |\n|---|---|---|---|---|\n";
  const nlohmann::json d = schema.defaults();
  for (const Field<R>& f : schema.fields) {
    const FieldInfo& i = f.info;
    std::string names = "`" + cli_flag(i.name) + "`", keys = "`" + i.name + "`";
    for (const std::string& a : i.aliases) {
      names += ", `" + cli_flag(a) + "`";
      keys += ", `" + a + "`";
    }
    const std::string def = default_text(i, d[i.name]);
    std::string allowed;
    if (!i.choices.empty()) {
      for (const std::string& c : i.choices) allowed += (allowed.empty() ? "" : " \\| ") + c;
    } else if (i.range) {
      allowed = range_text(*i.range);
    }
    t += "| " + names + " | " + keys + " | " + def + " | " + allowed + " | " + i.doc + " |\n";
  }
  return t;
}

}  // namespace dodeca::api
