#include "dodeca/api/schema.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/api/json.hpp"

namespace dodeca::api {
namespace {

using nlohmann::json;

/// The integer kinds' ranges, for the checks of both readers.
constexpr long double kIntMin = std::numeric_limits<int>::min(), kIntMax = std::numeric_limits<int>::max();
constexpr long double kLlMin = static_cast<long double>(std::numeric_limits<long long>::min());
constexpr long double kLlMax = static_cast<long double>(std::numeric_limits<long long>::max());
constexpr long double kU64Max = static_cast<long double>(std::numeric_limits<std::uint64_t>::max());

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

void check_range(const FieldInfo& f, double v, const std::string& text, const std::string& spelling) {
  if (f.range && !(v >= f.range->min && v <= f.range->max))
    throw InputError(out_of_range_message(*f.range, text, spelling));
}

void check_choice(const FieldInfo& f, const std::string& v, const std::string& spelling) {
  if (f.choices.empty()) return;
  for (const std::string& c : f.choices)
    if (c == v) return;
  std::string list;
  for (std::size_t k = 0; k < f.choices.size(); ++k)
    list += (k == 0 ? "" : k + 1 == f.choices.size() ? " or " : ", ") + f.choices[k];
  throw InputError(spelling + ": unknown " + f.name + " '" + v + "' (expected " + list + ")");
}

/// A finite number from JSON, else an error naming the field.
double json_number(const json& v, const std::string& spelling) {
  if (!v.is_number()) throw InputError(spelling + ": expected a number, got " + std::string(v.type_name()));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(spelling + ": must be finite");
  return d;
}

/// An integer from JSON (an integral float is accepted), within [lo, hi].
long double json_integer(const json& v, const std::string& spelling, long double lo, long double hi) {
  if (v.is_number_unsigned()) {
    const long double u = static_cast<long double>(v.get<std::uint64_t>());
    if (u > hi) throw InputError(spelling + ": " + v.dump() + " is out of range");
    return u;
  }
  if (v.is_number_integer()) {
    const long double i = static_cast<long double>(v.get<std::int64_t>());
    if (i < lo || i > hi) throw InputError(spelling + ": " + v.dump() + " is out of range");
    return i;
  }
  if (v.is_number_float() && std::isfinite(v.get<double>()) && std::floor(v.get<double>()) == v.get<double>()) {
    const long double d = v.get<double>();
    if (d < lo || d > hi) throw InputError(spelling + ": " + v.dump() + " is out of range");
    return d;
  }
  throw InputError(spelling + ": expected an integer, got " + v.dump());
}

/// The whole text as a number ("nan", "inf" and overflows included: a field's range refuses them
/// with its message), or an error naming the flag.
double text_number(const FieldInfo& f, const std::string& text, const std::string& spelling) {
  const char* b = text.c_str();
  char* end = nullptr;
  const double d = std::strtod(b, &end);
  if (text.empty() || end != b + text.size() || (!f.range && !std::isfinite(d)))
    throw InputError(spelling + ": expected a finite number, got '" + text + "'");
  return d;
}

long double text_integer(const std::string& text, const std::string& spelling, long double lo, long double hi) {
  const char* b = text.c_str();
  char* end = nullptr;
  errno = 0;
  const bool negative = !text.empty() && text[0] == '-';
  const long double v = negative ? static_cast<long double>(std::strtoll(b, &end, 10))
                                 : static_cast<long double>(std::strtoull(b, &end, 10));
  if (text.empty() || end != b + text.size() || errno == ERANGE)
    throw InputError(spelling + ": expected an integer, got '" + text + "'");
  if (v < lo || v > hi) throw InputError(spelling + ": " + text + " is out of range");
  return v;
}

template <class Int>
void set_integer(Int* p, const FieldInfo& f, long double v, const std::string& text, const std::string& spelling) {
  check_range(f, static_cast<double>(v), text, spelling);
  *p = static_cast<Int>(v);
}

}  // namespace

std::string cli_flag(const std::string& name) {
  std::string s = "--" + name;
  for (char& ch : s)
    if (ch == '_') ch = '-';
  return s;
}

std::string respelled(const std::string& message, FrontEnd front_end) {
  if (front_end == FrontEnd::kCli || message.rfind("--", 0) != 0) return message;
  const std::size_t colon = message.find(':');
  if (colon == std::string::npos || colon < 3) return message;
  std::string name = message.substr(2, colon - 2);
  for (char& ch : name) {
    if (ch == '-') ch = '_';
    else if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9'))) return message;
  }
  return name + message.substr(colon);
}

std::string spelled(const FieldInfo& f, FrontEnd front_end) {
  return front_end == FrontEnd::kCli ? cli_flag(f.name) : f.name;
}

namespace {

/// Numbers of a JSON list (nested lists flattened: a matrix's rows), each finite and in range.
std::vector<double> json_numbers(const FieldInfo& f, const json& v, const std::string& spelling) {
  std::vector<double> out;
  if (!v.is_array()) throw InputError(spelling + ": expected a list of numbers, got " + v.dump());
  for (const json& x : v) {
    if (x.is_array()) {
      for (double y : json_numbers(f, x, spelling)) out.push_back(y);
      continue;
    }
    const double d = json_number(x, spelling);
    check_range(f, d, plain(d), spelling);
    out.push_back(d);
  }
  return out;
}

std::vector<double> text_numbers(const FieldInfo& f, const std::string& text, const std::string& spelling);

Matrix6 matrix6(const FieldInfo& f, const std::vector<double>& v, const std::string& spelling) {
  Matrix6 S = Matrix6::Zero();
  if (v.size() == 6) {
    for (int i = 0; i < 6; ++i) S(i, i) = v[static_cast<std::size_t>(i)];
  } else if (v.size() == 36) {
    for (int i = 0; i < 36; ++i) S(i / 6, i % 6) = v[static_cast<std::size_t>(i)];
  } else {
    throw InputError(spelling + ": expected 6 " + (f.unit.empty() ? "values" : f.unit) +
                     " (diagonal) or 36 entries (row-major 6x6), got " + std::to_string(v.size()) + " numbers");
  }
  return S;
}

VectorX vector(const std::vector<double>& v) {
  return Eigen::Map<const VectorX>(v.data(), static_cast<Eigen::Index>(v.size()));
}

/// "AXIS=VALUE" items of JSON: a list of such strings, or an {axis: value} object.
std::vector<std::string> json_items(const json& v, const std::string& spelling) {
  std::vector<std::string> items;
  if (v.is_object()) {
    for (const auto& [axis, value] : v.items())
      items.push_back(axis + "=" + (value.is_number() ? plain(value.get<double>()) : value.dump()));
  } else if (v.is_array()) {
    for (const json& x : v) {
      if (!x.is_string()) throw InputError(spelling + ": expected \"AXIS=VALUE\" strings, got " + x.dump());
      items.push_back(x.get<std::string>());
    }
  } else {
    throw InputError(spelling + ": expected a list of \"AXIS=VALUE\" or an {axis: value} object, got " + v.dump());
  }
  return items;
}

AuthorityBounds authority_bounds(const FieldInfo& f, const std::vector<std::string>& items, const std::string& spelling) {
  AuthorityBounds out;
  for (const std::string& kv : items) {
    out.push_back(parse_authority_bound(kv, spelling));
    check_range(f, out.back().value, plain(out.back().value), spelling);
  }
  return out;
}

}  // namespace

void set_from_json(const ValuePtr& value, const FieldInfo& f, const json& v, const std::string& spelling) {
  const bool optional = std::holds_alternative<std::optional<double>*>(value) ||
                        std::holds_alternative<std::optional<Vector3>*>(value) ||
                        std::holds_alternative<std::optional<VectorX>*>(value) ||
                        std::holds_alternative<std::optional<Matrix6>*>(value);
  if (v.is_null() && !optional) return;  // absent: the default stays
  std::visit(Overloaded{
                 [&](bool* p) {
                   if (!v.is_boolean()) throw InputError(spelling + ": expected true or false, got " + v.dump());
                   *p = v.get<bool>();
                 },
                 [&](int* p) { set_integer(p, f, json_integer(v, spelling, kIntMin, kIntMax), v.dump(), spelling); },
                 [&](long long* p) { set_integer(p, f, json_integer(v, spelling, kLlMin, kLlMax), v.dump(), spelling); },
                 [&](std::uint64_t* p) { set_integer(p, f, json_integer(v, spelling, 0, kU64Max), v.dump(), spelling); },
                 [&](double* p) {
                   const double d = json_number(v, spelling);
                   check_range(f, d, plain(d), spelling);
                   *p = d;
                 },
                 [&](std::string* p) {
                   if (!v.is_string()) throw InputError(spelling + ": expected a string, got " + v.dump());
                   check_choice(f, v.get<std::string>(), spelling);
                   *p = v.get<std::string>();
                 },
                 [&](std::optional<double>* p) {
                   if (v.is_null()) return p->reset();
                   const double d = json_number(v, spelling);
                   check_range(f, d, plain(d), spelling);
                   *p = d;
                 },
                 [&](std::optional<Vector3>* p) {
                   if (v.is_null()) return p->reset();
                   if (!v.is_array() || v.size() != 3)
                     throw InputError(spelling + ": expected 3 numbers" + (f.unit.empty() ? "" : " (" + f.unit + ")") +
                                      ", got " + (v.is_array() ? std::to_string(v.size()) : v.dump()));
                   Vector3 x;
                   for (int k = 0; k < 3; ++k) {
                     x(k) = json_number(v[static_cast<std::size_t>(k)], spelling);
                     check_range(f, x(k), plain(x(k)), spelling);
                   }
                   *p = x;
                 },
                 [&](std::optional<VectorX>* p) {
                   if (v.is_null()) return p->reset();
                   *p = vector(json_numbers(f, v, spelling));
                 },
                 [&](std::optional<Matrix6>* p) {
                   if (v.is_null()) return p->reset();
                   *p = matrix6(f, json_numbers(f, v, spelling), spelling);
                 },
                 [&](AuthorityBounds* p) { *p = authority_bounds(f, json_items(v, spelling), spelling); },
             },
             value);
}

namespace {
std::vector<double> text_numbers(const FieldInfo& f, const std::string& text, const std::string& spelling) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string part; std::getline(ss, part, ',');) {
    const double d = text_number(f, part, spelling);
    check_range(f, d, plain(d), spelling);
    out.push_back(d);
  }
  return out;
}
}  // namespace

void set_from_text(const ValuePtr& value, const FieldInfo& f, const std::string& text, const std::string& spelling) {
  std::visit(Overloaded{
                 [&](bool* p) {
                   if (text != "true" && text != "false")
                     throw InputError(spelling + ": expected true or false, got '" + text + "'");
                   *p = text == "true";
                 },
                 [&](int* p) { set_integer(p, f, text_integer(text, spelling, kIntMin, kIntMax), text, spelling); },
                 [&](long long* p) { set_integer(p, f, text_integer(text, spelling, kLlMin, kLlMax), text, spelling); },
                 [&](std::uint64_t* p) {
                   if (!text.empty() && text[0] == '-')
                     throw InputError(spelling + ": " + text + " is out of range (allowed 0 to " +
                                      std::to_string(std::numeric_limits<std::uint64_t>::max()) + ")");
                   set_integer(p, f, text_integer(text, spelling, 0, kU64Max), text, spelling);
                 },
                 [&](double* p) {
                   const double d = text_number(f, text, spelling);
                   check_range(f, d, plain(d), spelling);
                   *p = d;
                 },
                 [&](std::string* p) {
                   check_choice(f, text, spelling);
                   *p = text;
                 },
                 [&](std::optional<double>* p) {
                   const double d = text_number(f, text, spelling);
                   check_range(f, d, plain(d), spelling);
                   *p = d;
                 },
                 [&](std::optional<Vector3>* p) {
                   std::vector<std::string> parts;
                   std::stringstream ss(text);
                   for (std::string part; std::getline(ss, part, ',');) parts.push_back(part);
                   if (parts.size() != 3)
                     throw InputError(spelling + ": expected 3 numbers x,y,z" +
                                      (f.unit.empty() ? "" : " (" + f.unit + ")") + ", got " +
                                      std::to_string(parts.size()));
                   Vector3 x;
                   for (int k = 0; k < 3; ++k) {
                     x(k) = text_number(f, parts[static_cast<std::size_t>(k)], spelling);
                     check_range(f, x(k), plain(x(k)), spelling);
                   }
                   *p = x;
                 },
                 [&](std::optional<VectorX>* p) { *p = vector(text_numbers(f, text, spelling)); },
                 [&](std::optional<Matrix6>* p) { *p = matrix6(f, text_numbers(f, text, spelling), spelling); },
                 [&](AuthorityBounds* p) {
                   std::vector<std::string> items;
                   std::stringstream ss(text);
                   for (std::string item; std::getline(ss, item, ',');) items.push_back(item);
                   *p = authority_bounds(f, items, spelling);
                 },
             },
             value);
}

json value_json(const ValuePtr& value) {
  return std::visit(Overloaded{
                        [](const std::optional<VectorX>* p) {
                          if (!*p) return json(nullptr);
                          json a = json::array();
                          for (double x : **p) a.push_back(x);
                          return a;
                        },
                        [](const std::optional<Matrix6>* p) {
                          if (!*p) return json(nullptr);
                          json a = json::array();
                          for (int r = 0; r < 6; ++r)
                            for (int c = 0; c < 6; ++c) a.push_back((**p)(r, c));
                          return a;
                        },
                        [](const std::optional<double>* p) { return *p ? json(**p) : json(nullptr); },
                        [](const std::optional<Vector3>* p) {
                          return *p ? json::array({(**p)(0), (**p)(1), (**p)(2)}) : json(nullptr);
                        },
                        [](const AuthorityBounds* p) {
                          json a = json::array();
                          for (const optimize::MinAuthority& m : *p)
                            a.push_back(std::string(allocation::subspace_names()[static_cast<std::size_t>(m.axis)]) + "=" + plain(m.value));
                          return a;
                        },
                        [](const auto* p) { return json(*p); },
                    },
                    value);
}

std::string value_placeholder(const ValuePtr& value) {
  return std::visit(Overloaded{
                        [](bool*) { return std::string(); },
                        [](int*) { return std::string("INT"); },
                        [](long long*) { return std::string("INT"); },
                        [](std::uint64_t*) { return std::string("INT"); },
                        [](std::string*) { return std::string("NAME"); },
                        [](std::optional<Vector3>*) { return std::string("X,Y,Z"); },
                        [](std::optional<VectorX>*) { return std::string("A,B,..."); },
                        [](std::optional<Matrix6>*) { return std::string("A,B,..."); },
                        [](AuthorityBounds*) { return std::string("AXIS=VALUE"); },
                        [](auto*) { return std::string("FLOAT"); },
                    },
                    value);
}

std::string default_text(const FieldInfo& f, const json& v) {
  if (!f.default_doc.empty()) return f.default_doc;
  if (v.is_null()) return "none";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return plain(v.get<double>()) + (f.unit.empty() ? "" : " " + f.unit);
  return v.dump() + (v.is_number() && !f.unit.empty() ? " " + f.unit : "");
}

bool is_flag(const ValuePtr& value) { return std::holds_alternative<bool*>(value); }

bool is_list(const ValuePtr& value) { return std::holds_alternative<AuthorityBounds*>(value); }

optimize::MinAuthority parse_authority_bound(const std::string& kv, const std::string& spelling) {
  const std::string at = spelling + ": " + kv + ": ";
  const auto eq = kv.find('=');
  if (eq == std::string::npos) throw InputError(at + "expected AXIS=VALUE (e.g. tz=2.5)");
  const std::string axis = kv.substr(0, eq), value = kv.substr(eq + 1);
  optimize::MinAuthority m;
  bool found = false;
  for (int k = 0; k < allocation::kNumSubspaces; ++k)
    if (axis == allocation::subspace_names()[static_cast<std::size_t>(k)]) {
      m.axis = static_cast<allocation::Subspace>(k);
      found = true;
    }
  if (!found)
    throw InputError(at + "unknown axis '" + axis + "' (expected thrust_3d, torque_3d, fx, fy, fz, tx, ty or tz)");
  const char* b = value.c_str();
  char* end = nullptr;
  m.value = std::strtod(b, &end);
  if (value.empty() || end != b + value.size()) throw InputError(at + "'" + value + "' is not a number");
  if (!std::isfinite(m.value) || m.value < 0.0) throw InputError(at + "must be finite and >= 0");
  return m;
}

}  // namespace dodeca::api
