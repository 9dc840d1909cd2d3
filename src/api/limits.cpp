#include "dodeca/api/limits.hpp"

#include <cmath>

#include "dodeca/api/json.hpp"
#include "dodeca/status.hpp"

namespace dodeca::api {

namespace {

/// A bound as written in the message: integers in full (10000000, not 1e+07), others as plain().
std::string bound(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  return plain(v);
}

}  // namespace

std::string range_text(const Limit& l) {
  return bound(l.min) + " to " + bound(l.max) + (l.unit[0] ? std::string(" ") + l.unit : std::string());
}

std::string out_of_range_message(const Limit& l, const std::string& value, const std::string& spelling) {
  return spelling + ": " + value + " is out of range (allowed " + range_text(l) + ")";
}

std::string out_of_range_message(const Limit& l, const std::string& value) {
  return out_of_range_message(l, value, l.option);
}

void check(const Limit& l, double v) {
  if (!(v >= l.min && v <= l.max)) throw InputError(out_of_range_message(l, plain(v)));
}

void check(const Limit& l, long long v) {
  if (!(static_cast<double>(v) >= l.min && static_cast<double>(v) <= l.max))
    throw InputError(out_of_range_message(l, std::to_string(v)));
}

}  // namespace dodeca::api
