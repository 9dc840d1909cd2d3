#pragma once
/// @file Capability "info": validity and vehicle model of a configuration (Sections II.C, III.A):
/// mass, inertia (eqs. 3–4), actuation matrix M_tt (Fact II.6), DOF, singular values, hover
/// feasibility and thrust-to-weight, the minimum-norm hover input.

#include <nlohmann/json.hpp>

#include "dodeca/config/configuration.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"

namespace dodeca::api {

struct InfoReport {
  Configuration config;
  VehicleSummary summary;
};

/// Computes the vehicle model of `c` (never throws for a valid configuration).
[[nodiscard]] InfoReport info(const Configuration& c);

/// The `dodeca info --json` object: name, modules, layers, valid, dof, mass_kg, inertia_kgm2,
/// center_of_mass, actuation_matrix, singular_values, hover_feasible, hover {status, message,
/// thrust_to_weight, input}, hover_input_pinv, rotor_tilts_deg, module_list, units.
[[nodiscard]] nlohmann::json to_json(const InfoReport& r);

/// The `dodeca list --json` object: {"configurations": [{name, description, modules, layers, dof}]}
/// for every built-in, in the order of builtin_list().
[[nodiscard]] nlohmann::json builtins_json();

/// One entry of `module_list`: index, lattice, layer, position_m, rotor, rotor_index, tilt_deg,
/// azimuth_deg, spin.
[[nodiscard]] nlohmann::json module_json(const Configuration& c, int i);

}  // namespace dodeca::api
