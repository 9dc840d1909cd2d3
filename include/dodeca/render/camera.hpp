#pragma once
/// @file Orthographic cameras for pictures of vehicles (docs/render.md).
///
/// Convention: a camera is a rotation R_SB from the body frame B to the screen frame S whose rows
/// are the screen's right axis, up axis and the unit vector pointing from the scene towards the
/// viewer. Screen coordinates (x right, y up) are in the units of the body frame (inradius
/// units for vehicles); depth grows towards the viewer, so the painter draws ascending depth.
/// Every view is given by the viewer's azimuth (from +x towards +y) and elevation (from the
/// horizontal plane towards +z):
///   - top:   elevation 90°, azimuth −90°: looks down −z, +x right, +y up;
///   - front: elevation 0°,  azimuth −90°: viewer on −y looking along +y, +x right, +z up;
///   - iso:   elevation kIsoElevationDeg, azimuth kIsoAzimuthDeg (viewer front-right, above).

#include <string>

#include "dodeca/types.hpp"

namespace dodeca::render {

using Vector2 = Eigen::Vector2d;

/// The named views of `dodeca render --view`.
enum class View { kIso, kTop, kFront };

/// Viewer azimuth of the iso view, degrees from +x towards +y (the viewer stands at −y, +x side).
inline constexpr double kIsoAzimuthDeg = -70.0;
/// Viewer elevation of the iso view, degrees above the horizontal plane.
inline constexpr double kIsoElevationDeg = 28.0;

/// "iso", "top" or "front".
[[nodiscard]] const char* view_name(View v) noexcept;

/// Parses a view name. @throws InputError "view: unknown view 'x' (expected iso, top or front)".
[[nodiscard]] View parse_view(const std::string& name);

/// An orthographic camera (see the file comment for the frame convention).
class Camera {
 public:
  /// Camera of a viewer at azimuth `azimuth_deg` and elevation `elevation_deg` (degrees) looking
  /// at the origin, with the body +z axis projected upwards (for |elevation| = 90° the screen's
  /// up axis is the horizontal direction at azimuth + 180°, i.e. +y for azimuth −90°).
  static Camera from_azimuth_elevation(double azimuth_deg, double elevation_deg);
  /// The camera of a named view.
  static Camera for_view(View v);

  /// Screen position (x right, y up) of body-frame point `p_B`.
  [[nodiscard]] Vector2 project(const Vector3& p_B) const { return (R_SB_.topRows<2>() * p_B); }
  /// Depth of `p_B` along the viewing axis: larger is nearer to the viewer.
  [[nodiscard]] double depth(const Vector3& p_B) const { return R_SB_.row(2).dot(p_B); }
  /// Unit vector from the scene towards the viewer, body frame.
  [[nodiscard]] Vector3 toward_viewer() const { return R_SB_.row(2).transpose(); }
  /// The rotation body -> screen (rows: right, up, towards viewer).
  [[nodiscard]] const Matrix3& R_SB() const noexcept { return R_SB_; }

 private:
  explicit Camera(const Matrix3& R_SB) : R_SB_(R_SB) {}
  Matrix3 R_SB_;
};

}  // namespace dodeca::render
