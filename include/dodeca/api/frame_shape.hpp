#pragma once
/// @file The frame of a structure report and its deformation, as JSON for a 3-D view: joints,
/// members and the load case's joint translations and member axial loads (Section IV).

#include <nlohmann/json.hpp>

#include "dodeca/api/structure.hpp"

namespace dodeca::api {

/// {joints_m (n^jt × 3, body frame, metres), members (n^mb × 2 joint indices), displacement_m
/// (n^jt × 3, the load case's joint translations), axial_load_n (n^mb, tension positive),
/// load_case (its name)}. Displacements are empty arrays when the load case has none.
[[nodiscard]] nlohmann::json frame_shape_json(const StructureReport& r);

}  // namespace dodeca::api
