#pragma once
/// @file Where a front end's configuration comes from: a built-in name or a file, plus module
/// parameter overrides written KEY=VALUE (the CLI's `--set`, the Python keyword `module=`).

#include <string>
#include <vector>

#include "dodeca/config/configuration.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::api {

/// A configuration argument as the user gives it.
struct ConfigSource {
  std::string config;                  ///< built-in name or path of a configuration file
  std::vector<std::string> overrides;  ///< KEY=VALUE module parameter overrides, applied in order
  double rotor_tol_deg = tol::kRotorMatchDeg;
};

/// Loads `source.config` and applies the overrides. @throws InputError naming the file, the
/// JSON path or the override at fault.
[[nodiscard]] Configuration load(const ConfigSource& source);

/// Applies KEY=VALUE overrides of the `module` object (docs/configuration.md): KEY is a key of
/// that object, nested with a dot (`tube.wall_m=0.0015`); VALUE is JSON, or a bare string
/// (`preset=prototype`). `preset=NAME` resets every field to that preset first, whatever its
/// position in the list. @throws InputError naming the override (prefixed `--set`).
[[nodiscard]] Configuration apply_overrides(const Configuration& c, const std::vector<std::string>& overrides);

/// Refuses an output path that names the same file as the configuration file read (compared with
/// std::filesystem::equivalent, or the normalised paths when the output does not exist yet), so
/// that no verb overwrites its own input. Empty `output` and built-in names pass.
/// @throws InputError "<option> <output>: is the input configuration file; choose another path".
void refuse_input_as_output(const ConfigSource& source, const std::string& option, const std::string& output);

}  // namespace dodeca::api
