#include "dodeca/render/camera.hpp"

#include <cmath>
#include <numbers>

#include "dodeca/status.hpp"

namespace dodeca::render {

const char* view_name(View v) noexcept {
  switch (v) {
    case View::kIso: return "iso";
    case View::kTop: return "top";
    case View::kFront: return "front";
  }
  return "iso";
}

View parse_view(const std::string& name) {
  if (name == "iso") return View::kIso;
  if (name == "top") return View::kTop;
  if (name == "front") return View::kFront;
  throw InputError("view: unknown view '" + name + "' (expected iso, top or front)");
}

Camera Camera::from_azimuth_elevation(double azimuth_deg, double elevation_deg) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double az = azimuth_deg * kDeg;
  const double el = elevation_deg * kDeg;
  const Vector3 toward(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  // Right = horizontal direction perpendicular to the viewer's azimuth (e_z × d normalised, taken
  // from the azimuth so that it is defined at |elevation| = 90° as well); up completes the frame.
  const Vector3 right(-std::sin(az), std::cos(az), 0.0);
  const Vector3 up = toward.cross(right);
  Matrix3 R;
  R.row(0) = right.transpose();
  R.row(1) = up.normalized().transpose();
  R.row(2) = toward.transpose();
  return Camera(R);
}

Camera Camera::for_view(View v) {
  switch (v) {
    case View::kTop: return from_azimuth_elevation(-90.0, 90.0);
    case View::kFront: return from_azimuth_elevation(-90.0, 0.0);
    case View::kIso: break;
  }
  return from_azimuth_elevation(kIsoAzimuthDeg, kIsoElevationDeg);
}

}  // namespace dodeca::render
