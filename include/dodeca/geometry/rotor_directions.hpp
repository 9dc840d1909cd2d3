#pragma once
/// @file Feasible rotor orientations H (Definition II.8) and their tilt groups (Fig. 5).

#include <string>
#include <vector>

#include "dodeca/geometry/dodecahedron.hpp"

namespace dodeca::geometry {

inline constexpr int kNumDirections = kNumVertices;

/// One feasible rotor direction η ∈ H.
struct RotorDirection {
  int index;            ///< index in rotor_directions() (= index of the vertex of D it points to)
  Vector3 eta;          ///< unit vector, body frame
  double tilt_deg;      ///< angle from +z, degrees
  double azimuth_deg;   ///< atan2(η_y, η_x) in [0, 360), degrees (0 for the vertical ones)
  int tilt_group;       ///< 0..5 for tilts 0°, 41.81°, 70.53°, 109.47°, 138.19°, 180°
  std::vector<int> rotations;  ///< the indices g in S^D with R_g e_z = η (exactly 3)
};

/// H: the 20 normalised vertices of D, in vertex order (index 0 is "up" = +z).
[[nodiscard]] const std::vector<RotorDirection>& rotor_directions();

/// Index of "up" (+z) and "down" (−z) in rotor_directions().
[[nodiscard]] int up_direction();
[[nodiscard]] int down_direction();

/// Index of the direction of H nearest to `v` (need not be unit; must be non-zero and finite),
/// with the angle to it in degrees in `angle_deg` if non-null.
[[nodiscard]] int nearest_direction(const Vector3& v, double* angle_deg = nullptr);

/// Index of the direction of H that the 120° rotation about +z maps `index` to (the rotation of
/// lattice.hpp's rotate_120_about_z; it belongs to S^D, so H maps to itself).
/// @throws InputError if index is not in 0..19.
[[nodiscard]] int rotate_rotor_120_about_z(int index);

/// Unit vector from tilt and azimuth in degrees.
[[nodiscard]] Vector3 direction_from_tilt_azimuth(double tilt_deg, double azimuth_deg);

/// The six distinct tilt angles of H in degrees, ascending.
[[nodiscard]] const std::array<double, 6>& tilt_groups_deg();

}  // namespace dodeca::geometry
