#include "dodeca/api/config_source.hpp"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dodeca/api/limits.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/status.hpp"

namespace dodeca::api {

Configuration load(const ConfigSource& source) {
  check(limits::kRotorTolerance, source.rotor_tol_deg);
  const Configuration c = load_config(source.config, source.rotor_tol_deg);
  return source.overrides.empty() ? c : apply_overrides(c, source.overrides);
}

void refuse_input_as_output(const ConfigSource& source, const std::string& option, const std::string& output) {
  namespace fs = std::filesystem;
  if (output.empty() || is_builtin(source.config)) return;
  std::error_code ec;
  bool same = fs::equivalent(source.config, output, ec);
  if (ec) same = fs::weakly_canonical(source.config, ec) == fs::weakly_canonical(output, ec) && !ec;
  if (same) throw InputError(option + " " + output + ": is the input configuration file; choose another path");
}

Configuration apply_overrides(const Configuration& c, const std::vector<std::string>& overrides) {
  nlohmann::json p = module_params_to_json(c.params());
  // preset=NAME resets every field, so it is applied before the other overrides.
  std::vector<std::string> ordered = overrides;
  std::stable_partition(ordered.begin(), ordered.end(), [](const std::string& kv) { return kv.rfind("preset=", 0) == 0; });
  for (const auto& kv : ordered) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--set " + kv + ": expected KEY=VALUE (e.g. mass_kg=2.1)");
    const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
    nlohmann::json v;
    try {
      v = nlohmann::json::parse(value);
    } catch (const nlohmann::json::exception&) {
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

}  // namespace dodeca::api
