#pragma once
/// @file Rotor discs and their overlap seen from above (Section VI.C, fig. 17).
///
/// The rotor disc of module i is the disc of radius r (propeller radius in inradius units) centred
/// at p_i in the plane through p_i perpendicular to η_i. Seen from above (top view, looking down
/// −z) it is an ellipse with semi-axes r and r |η_z|. Two discs overlap in the top view when their
/// ellipses intersect; a lower rotor then works in the wake of an upper one, which costs thrust
/// efficiency (Section VI.C: about 14 % more motor input for the tetrahedron configurations).

#include <string>
#include <vector>

#include "dodeca/config/configuration.hpp"
#include "dodeca/render/camera.hpp"

namespace dodeca::render {

/// Propeller radius of the prototype: 39.3 cm diameter (Section VI.A), metres.
inline constexpr double kPropellerRadiusM = 0.1965;

/// Rotor disc radius of `c` in inradius units: propeller_radius_m / c.params().inradius_m.
[[nodiscard]] double rotor_disc_radius(const Configuration& c, double propeller_radius_m = kPropellerRadiusM);

/// `segments` points on the rim of the rotor disc of module `i` (body frame, inradius units),
/// counter-clockwise about η_i. @throws InputError if `i` is out of range or segments < 3.
[[nodiscard]] std::vector<Vector3> rotor_disc_rim(const Configuration& c, int i, double radius, int segments);

/// Options of `rotor_overlaps`.
struct OverlapOptions {
  double propeller_radius_m = kPropellerRadiusM;
  /// Polygon vertices per ellipse; the inscribed polygon underestimates an area by a relative
  /// (2π/n)²/6 ≈ 6.3e-6 at n = 1024.
  int segments = 1024;
  /// Pairs whose overlap fraction is at most this are not reported (numerical contact).
  double min_fraction = 1e-6;
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Overlap of the top-view projections of two rotor discs.
struct RotorOverlap {
  int i = 0;  ///< lower index
  int j = 0;  ///< higher index
  /// area(E_i ∩ E_j) / min(area E_i, area E_j), E the top-view ellipses: the part of the smaller
  /// projected disc covered by the other (1 = fully covered). For two horizontal discs this is
  /// the covered fraction of a rotor disc.
  double fraction = 0.0;
  double area_m2 = 0.0;  ///< area(E_i ∩ E_j) in m²
  double height_difference_m = 0.0;  ///< z_j − z_i of the disc centres
};

/// All pairs i < j whose rotor discs overlap in the top view (fig. 17), by exact intersection of
/// the inscribed convex polygons of the two ellipses. @throws InputError for invalid options.
[[nodiscard]] std::vector<RotorOverlap> rotor_overlaps(const Configuration& c, const OverlapOptions& options = {});

/// Signed area of a polygon (positive if counter-clockwise in x-right, y-up coordinates).
[[nodiscard]] double signed_area(const std::vector<Vector2>& polygon);

/// Intersection of two convex polygons (any orientation; Sutherland–Hodgman), counter-clockwise.
/// Empty if they do not intersect.
[[nodiscard]] std::vector<Vector2> convex_intersection(const std::vector<Vector2>& a, const std::vector<Vector2>& b);

}  // namespace dodeca::render
