#include "cli_common.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/tolerances.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {

nlohmann::json to_json(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    j.push_back(row);
  }
  return j;
}

nlohmann::json to_json_vector(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v(i));
  return j;
}

void add_config_args(CLI::App* cmd, ConfigArgs& args) {
  cmd->add_option("CONFIG", args.config, "built-in name (see `dodeca list`) or configuration file (JSON)")->required();
  cmd->add_option("--set", args.overrides,
                  "override a module parameter, KEY=VALUE (keys of the file's \"module\" object, e.g. "
                  "mass_kg=2.1, u_max=0.9, tube.wall_m=0.0015, preset=prototype); repeatable");
  cmd->add_option("--rotor-tolerance", args.rotor_tol_deg,
                  "angle (deg) within which a file's rotor direction is matched to H")
      ->default_val(tol::kRotorMatchDeg)
      ->check(CLI::PositiveNumber);
}

Configuration load_config_args(const ConfigArgs& args) {
  Configuration c = load_config(args.config, args.rotor_tol_deg);
  if (args.overrides.empty()) return c;
  nlohmann::json p = module_params_to_json(c.params());
  // preset=NAME resets every field, so it is applied before the other overrides.
  std::vector<std::string> ordered = args.overrides;
  std::stable_partition(ordered.begin(), ordered.end(), [](const std::string& kv) { return kv.rfind("preset=", 0) == 0; });
  for (const auto& kv : ordered) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--set " + kv + ": expected KEY=VALUE (e.g. mass_kg=2.1)");
    const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
    nlohmann::json v;
    try {
      v = nlohmann::json::parse(value);
    } catch (const nlohmann::json::parse_error&) {
      v = value;  // a bare string, e.g. preset=prototype
    }
    const auto dot = key.find('.');
    if (dot == std::string::npos) {
      if (!p.contains(key)) throw InputError("--set " + kv + ": unknown module parameter '" + key + "'");
      p[key] = v;
    } else {
      const std::string outer = key.substr(0, dot), inner = key.substr(dot + 1);
      if (!p.contains(outer) || !p[outer].is_object() || !p[outer].contains(inner))
        throw InputError("--set " + kv + ": unknown module parameter '" + key + "'");
      p[outer][inner] = v;
    }
    if (key == "preset") p = module_params_to_json(module_preset(v.is_string() ? v.get<std::string>() : value));
  }
  return c.with_params(module_params_from_json(p, "--set"));
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

std::string Table::str() const {
  std::vector<std::size_t> w(header_.size(), 0);
  for (std::size_t c = 0; c < header_.size(); ++c) w[c] = header_[c].size();
  for (const auto& r : rows_)
    for (std::size_t c = 0; c < r.size() && c < w.size(); ++c) w[c] = std::max(w[c], r[c].size());
  std::ostringstream s;
  auto line = [&](const std::vector<std::string>& r) {
    for (std::size_t c = 0; c < w.size(); ++c) {
      const std::string cell = c < r.size() ? r[c] : "";
      s << (c ? "  " : "") << std::left << std::setw(static_cast<int>(w[c])) << cell;
    }
    s << "\n";
  };
  line(header_);
  std::size_t total = 0;
  for (auto x : w) total += x + 2;
  s << std::string(total > 2 ? total - 2 : 0, '-') << "\n";
  for (const auto& r : rows_) line(r);
  return s.str();
}

std::string html_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += ch;
    }
  }
  return o;
}

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace dodeca::cli
