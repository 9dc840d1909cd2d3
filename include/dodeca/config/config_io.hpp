#pragma once
/// @file Configuration file format, version 1 (JSON, docs/configuration.md): reader and writer.

#include <nlohmann/json.hpp>
#include <string>

#include "dodeca/config/configuration.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca {

inline constexpr const char* kConfigFormat = "dodeca-config";
inline constexpr int kConfigVersion = 1;

/// Parses a configuration object. Every error names the JSON path at fault
/// ("modules[3].rotor: ..."). @throws InputError.
[[nodiscard]] Configuration config_from_json(const nlohmann::json& j, double rotor_tol_deg = tol::kRotorMatchDeg);

/// Parses JSON text holding a configuration object. @throws InputError: "not valid JSON: ..."
/// (with the byte position), or the errors of config_from_json.
[[nodiscard]] Configuration config_from_text(const std::string& text, double rotor_tol_deg = tol::kRotorMatchDeg);

/// Parses one entry of `modules` ({lattice, rotor, spin}; rotor "up" / "down", [x, y, z] or
/// {tilt_deg, azimuth_deg}, matched to H within `rotor_tol_deg`). Errors name `path`
/// ("modules[3].rotor: ..."). @throws InputError.
[[nodiscard]] ModuleSpec module_spec_from_json(const nlohmann::json& m, const std::string& path,
                                               double rotor_tol_deg = tol::kRotorMatchDeg);

/// Parses module parameters (`module` object: preset and/or overrides). @throws InputError.
[[nodiscard]] ModuleParams module_params_from_json(const nlohmann::json& j, const std::string& path = "module");

/// Writes a configuration object. Rotors are written as exact direction vectors ([x, y, z] with
/// 17 significant digits) so that config_from_json(config_to_json(c)) reproduces c exactly.
[[nodiscard]] nlohmann::json config_to_json(const Configuration& c);
[[nodiscard]] nlohmann::json module_params_to_json(const ModuleParams& p);

/// Reads a file. @throws InputError naming the file (missing, not JSON with line/column, invalid).
[[nodiscard]] Configuration load_config_file(const std::string& path, double rotor_tol_deg = tol::kRotorMatchDeg);
/// The text of the configuration file save_config_file writes: config_to_json(c) as pretty JSON
/// (2-space indent) and a final newline.
[[nodiscard]] std::string config_file_text(const Configuration& c);
/// Writes a file (config_file_text). @throws InputError if it cannot be written.
void save_config_file(const Configuration& c, const std::string& path);

/// CONFIG argument of the CLI: a built-in name or a file path. @throws InputError.
[[nodiscard]] Configuration load_config(const std::string& name_or_path, double rotor_tol_deg = tol::kRotorMatchDeg);

}  // namespace dodeca
