#include "dodeca/geometry/lattice.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/status.hpp"

namespace dodeca::geometry {

const std::array<LatticePoint, kNumNeighbours>& neighbour_offsets() {
  static const std::array<LatticePoint, kNumNeighbours> n = [] {
    std::array<LatticePoint, kNumNeighbours> o{};
    int k = 0;
    for (int zero = 0; zero < 3; ++zero)
      for (int s1 : {1, -1})
        for (int s2 : {1, -1}) {
          LatticePoint q{0, 0, 0};
          const int a = (zero + 1) % 3, b = (zero + 2) % 3;
          q[static_cast<std::size_t>(std::min(a, b))] = s1;
          q[static_cast<std::size_t>(std::max(a, b))] = s2;
          o[static_cast<std::size_t>(k++)] = q;
        }
    return o;
  }();
  return n;
}

bool is_lattice_point(const LatticePoint& q) noexcept { return (q[0] + q[1] + q[2]) % 2 == 0; }

Vector3 lattice_to_body(const LatticePoint& q) {
  static const Matrix3 R = standard_to_body();
  return kCubeEdge * (R * Vector3(q[0], q[1], q[2]));
}

LatticePoint body_to_lattice(const Vector3& p, double tol, const std::string& what) {
  static const Matrix3 Rt = standard_to_body().transpose();
  const Vector3 s = Rt * p / kCubeEdge;
  LatticePoint q{static_cast<int>(std::lround(s.x())), static_cast<int>(std::lround(s.y())),
                 static_cast<int>(std::lround(s.z()))};
  if ((lattice_to_body(q) - p).norm() > tol || !is_lattice_point(q)) {
    std::ostringstream msg;
    msg << what << ": position (" << p.x() << ", " << p.y() << ", " << p.z() << ") is not a lattice point";
    throw InputError(msg.str());
  }
  return q;
}

int layer_of(const LatticePoint& q) noexcept {
  const int s = q[0] + q[1] + q[2];
  return s >= 0 ? s / 2 : -((-s + 1) / 2);
}

LatticePoint operator+(const LatticePoint& a, const LatticePoint& b) noexcept {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
LatticePoint operator-(const LatticePoint& a, const LatticePoint& b) noexcept {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

LatticePoint rotate_120_about_z(const LatticePoint& q) noexcept { return {q[2], q[0], q[1]}; }

}  // namespace dodeca::geometry
