#include "dodeca/geometry/rotor_directions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dodeca/geometry/rotation_group.hpp"
#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::geometry {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::vector<RotorDirection> build() {
  const auto& d = dodecahedron();
  const auto& group = rotation_group();
  const auto& tilts = tilt_groups_deg();
  std::vector<RotorDirection> h;
  for (int i = 0; i < kNumVertices; ++i) {
    RotorDirection r;
    r.index = i;
    r.eta = d.vertices[i].normalized();
    r.tilt_deg = std::acos(std::clamp(r.eta.z(), -1.0, 1.0)) * kRadToDeg;
    const double horiz = std::hypot(r.eta.x(), r.eta.y());
    r.azimuth_deg = horiz < tol::kGeometry ? 0.0 : std::atan2(r.eta.y(), r.eta.x()) * kRadToDeg;
    if (r.azimuth_deg < 0) r.azimuth_deg += 360.0;
    // The tilt group is the nearest of the six angles (acos loses digits near 0° and 180°).
    r.tilt_group = 0;
    for (int g = 1; g < 6; ++g)
      if (std::abs(r.tilt_deg - tilts[static_cast<std::size_t>(g)]) <
          std::abs(r.tilt_deg - tilts[static_cast<std::size_t>(r.tilt_group)]))
        r.tilt_group = g;
    r.tilt_deg = tilts[static_cast<std::size_t>(r.tilt_group)];
    // H = {R e_z | R in S^D}: the rotations reaching η (Definition II.8).
    for (int g = 0; g < kGroupOrder; ++g)
      if ((group[static_cast<std::size_t>(g)].R * Vector3::UnitZ() - r.eta).norm() < tol::kGeometry)
        r.rotations.push_back(g);
    if (r.rotations.size() != 3) throw std::logic_error("rotor directions: direction not reached by 3 rotations");
    h.push_back(std::move(r));
  }
  return h;
}

}  // namespace

const std::array<double, 6>& tilt_groups_deg() {
  // Angles between the top vertex and the others: acos(±1), acos(±√5/3), acos(±1/3).
  static const std::array<double, 6> t = {0.0,
                                          std::acos(std::sqrt(5.0) / 3.0) * kRadToDeg,
                                          std::acos(1.0 / 3.0) * kRadToDeg,
                                          std::acos(-1.0 / 3.0) * kRadToDeg,
                                          std::acos(-std::sqrt(5.0) / 3.0) * kRadToDeg,
                                          180.0};
  return t;
}

const std::vector<RotorDirection>& rotor_directions() {
  static const std::vector<RotorDirection> h = build();
  return h;
}

int up_direction() { return 0; }

int down_direction() {
  static const int down = nearest_direction(-Vector3::UnitZ());
  return down;
}

int nearest_direction(const Vector3& v, double* angle_deg) {
  if (!v.allFinite() || v.norm() == 0.0) throw InputError("rotor direction: must be a finite non-zero vector");
  const Vector3 u = v.normalized();
  const auto& d = dodecahedron();
  int best = 0;
  double best_dot = -2.0;
  for (int i = 0; i < kNumVertices; ++i) {
    const double c = u.dot(d.vertices[i].normalized());
    if (c > best_dot) {
      best_dot = c;
      best = i;
    }
  }
  if (angle_deg) *angle_deg = std::acos(std::clamp(best_dot, -1.0, 1.0)) * kRadToDeg;
  return best;
}

int rotate_rotor_120_about_z(int index) {
  static const std::vector<int> image = [] {
    const Matrix3 Rz = Eigen::AngleAxisd(2.0 * M_PI / 3.0, Vector3::UnitZ()).toRotationMatrix();
    std::vector<int> m;
    for (const auto& d : rotor_directions()) m.push_back(nearest_direction(Rz * d.eta));
    return m;
  }();
  if (index < 0 || index >= static_cast<int>(image.size()))
    throw InputError("rotor index " + std::to_string(index) + " not in H (0.." + std::to_string(image.size() - 1) + ")");
  return image[static_cast<std::size_t>(index)];
}

Vector3 direction_from_tilt_azimuth(double tilt_deg, double azimuth_deg) {
  const double t = tilt_deg / kRadToDeg, a = azimuth_deg / kRadToDeg;
  return Vector3(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t));
}

}  // namespace dodeca::geometry
