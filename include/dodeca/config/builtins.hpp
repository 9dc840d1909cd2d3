#pragma once
/// @file The built-in configuration library (docs/configuration.md, built-ins). Names are part of the interface.

#include <string>
#include <vector>

#include "dodeca/config/configuration.hpp"

namespace dodeca {

struct BuiltinInfo {
  std::string name;
  std::string description;
};

/// Names and one-line descriptions of the built-ins, in the order of the built-in table of docs/configuration.md.
[[nodiscard]] const std::vector<BuiltinInfo>& builtin_list();

/// True if `name` is a built-in.
[[nodiscard]] bool is_builtin(const std::string& name);

/// The built-in `name` with the given module parameters (default: preset "prototype").
/// @throws InputError for an unknown name (the message lists the valid ones).
[[nodiscard]] Configuration builtin(const std::string& name, const ModuleParams& params = ModuleParams{});

}  // namespace dodeca
