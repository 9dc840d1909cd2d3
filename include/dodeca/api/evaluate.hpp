#pragma once
/// @file Capability "evaluate": everything a designer wants to see after each edit of a vehicle,
/// in one call fast enough for a live panel — validity (the message and the JSON path at fault),
/// the vehicle model (as `info`), the authority of the Moore–Penrose allocation (Fact III.2) and
/// of the largest-sphere allocation (Program III.2), wake conflicts (eq. 38), rotor-disc overlaps
/// (fig. 17) and the free sites where a module can be added, each with its feasible rotors.
///
/// Feasible rotor at a free site: a direction η of H such that a module added at that site with
/// rotor η takes part in no wake conflict with the vehicle (the wake model of
/// optimize::in_wake): the new module is in no existing module's wake, and no existing module is
/// in the new module's wake. The first condition does not depend on η, so a site inside a wake
/// has no feasible rotor; `in_wake_of` lists the modules whose wake it is in.

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/api/info.hpp"
#include "dodeca/config/configuration.hpp"
#include "dodeca/optimize/scoring.hpp"
#include "dodeca/render/rotor_overlap.hpp"

namespace dodeca::api {

/// Relative bracket (upper − lower) / upper at which the sphere program stops. The live panel
/// shows three significant digits; the Lawson iteration reaches 1e-3 in a few iterations but
/// needs hundreds for 1e-4 and over a thousand for 1e-6 at 16 modules (bench/designer_bench).
inline constexpr double kEvaluateSphereTolerance = 1e-3;
/// Ellipse polygon vertices of the overlap test: the inscribed polygon underestimates an area by
/// (2π/n)²/6 ≈ 1.6e-3 relative at n = 64, enough to flag and size an overlap in the panel.
inline constexpr int kEvaluateOverlapSegments = 64;

struct EvaluateRequest {
  bool authority = true;                    ///< pinv and sphere authority (skipped when false)
  bool free_sites = true;                   ///< the free sites and their feasible rotors
  double sphere_tolerance = kEvaluateSphereTolerance;
  int overlap_segments = kEvaluateOverlapSegments;
  double wake_disc_radius_m = optimize::kWakeDiscRadius;  ///< rotor disc of the wake model (m)
  /// Reason the request is invalid (naming the field), or empty.
  [[nodiscard]] std::string validate() const;
};

/// The authority of the two allocations, or why there is none (the vehicle cannot hover at
/// u^h = M_tt⁺ t^h strictly inside the input box).
struct EvaluateAuthority {
  bool available = false;
  std::string message;               ///< why not available
  allocation::Authority pinv;        ///< closed form of C = M_tt⁺ (Definition III.6)
  allocation::Authority sphere;      ///< of the largest-sphere C (Program III.2)
  double pinv_radius = 0.0;          ///< sphere radius of C = M_tt⁺
  double sphere_radius = 0.0;        ///< optimal sphere radius: certified lower bound
  double sphere_upper = 0.0;         ///< certified upper bound of the optimum
  bool sphere_converged = false;     ///< (upper − radius) ≤ sphere_tolerance · upper
  int sphere_iterations = 0;
};

/// A lattice point where one more module keeps the configuration valid.
struct FreeSite {
  LatticePoint lattice{0, 0, 0};
  Vector3 position_m = Vector3::Zero();  ///< in the current vehicle's centred body frame
  int layer = 0;                         ///< layer index, same origin as Configuration::layer
  std::vector<int> in_wake_of;           ///< modules whose wake contains the site
  std::vector<int> rotors;               ///< feasible rotor directions (indices into H), ascending
};

struct EvaluateReport {
  bool valid = false;
  std::string error;                     ///< the configuration's error message (invalid only)
  std::string error_path;                ///< the JSON path at fault ("modules[3].rotor"), or empty
  std::optional<InfoReport> info;        ///< valid only
  EvaluateAuthority authority;
  std::vector<std::array<int, 2>> wake;  ///< (x, y): module x in the wake of module y
  std::vector<render::RotorOverlap> overlaps;
  std::vector<FreeSite> sites;
  /// Per module: the rotors it could have without a wake conflict with the others (the same rule
  /// as for a free site, the module itself left out), and the modules whose wake it is in.
  std::vector<std::vector<int>> module_rotors;
  std::vector<std::vector<int>> module_in_wake_of;
  EvaluateRequest request;
};

/// Evaluates a configuration object in the file format (docs/configuration.md). An invalid one is
/// not an error: the report says valid = false with the message and the path at fault.
/// @throws InputError for an invalid request.
[[nodiscard]] EvaluateReport evaluate(const nlohmann::json& config, const EvaluateRequest& request = {});

/// Evaluates a valid configuration. @throws InputError for an invalid request.
[[nodiscard]] EvaluateReport evaluate(const Configuration& c, const EvaluateRequest& request = {});

/// The feasible rotors at `site` (see the file comment), indices into H, ascending; `in_wake_of`
/// receives the modules whose wake contains the site when not null. `skip` leaves one module of
/// `c` out (the rotors module `skip` could have at its own site), -1 none.
[[nodiscard]] std::vector<int> feasible_rotors(const Configuration& c, const LatticePoint& site,
                                               double wake_disc_radius_m, std::vector<int>* in_wake_of = nullptr,
                                               int skip = -1);

/// The JSON path at the start of a configuration error message ("modules[3].rotor: ..." gives
/// "modules[3].rotor"), or empty when the message does not start with one.
[[nodiscard]] std::string json_path_of(const std::string& message);

/// The evaluate object: valid, error {message, path} (null when valid), info (the `dodeca info
/// --json` object), authority {available, message, pinv {thrust_3d … tz, radius}, sphere {…,
/// radius, upper, converged, iterations}}, wake_conflicts [{module, in_wake_of}], rotor_overlaps
/// [{i, j, fraction, area_m2, height_difference_m}], free_sites [{lattice, position_m, layer,
/// in_wake_of, rotors}], module_rotors, module_in_wake_of, rotor_directions [{index, rotor,
/// tilt_deg, azimuth_deg}] (H, for the indices of `rotors`), module_geometry {vertices, edges,
/// lattice_matrix, rotor_disc_radius_m, inradius_m (valid only)} for drawing.
[[nodiscard]] nlohmann::json to_json(const EvaluateReport& r);

}  // namespace dodeca::api
