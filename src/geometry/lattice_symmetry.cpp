#include "dodeca/geometry/lattice_symmetry.hpp"

#include <algorithm>
#include <stdexcept>

#include "dodeca/geometry/dodecahedron.hpp"

namespace dodeca::geometry {

namespace {

/// Directions of H are unit vectors at least 41° apart: an image within this of one is that one.
constexpr double kImageTolerance = 1e-9;

/// The 48 signed permutation matrices of Z³ (the point group of the FCC lattice of lattice.hpp).
std::vector<std::array<std::array<int, 3>, 3>> signed_permutations() {
  std::vector<std::array<std::array<int, 3>, 3>> out;
  std::array<int, 3> perm{0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      std::array<std::array<int, 3>, 3> m{};
      for (int r = 0; r < 3; ++r)
        m[static_cast<std::size_t>(r)][static_cast<std::size_t>(perm[static_cast<std::size_t>(r)])] = (signs >> r) & 1 ? -1 : 1;
      out.push_back(m);
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return out;
}

/// g as a map of H, or false if some direction of H has no image in H.
bool rotor_images(const Matrix3& body, std::array<int, kNumDirections>& image) {
  const auto& H = rotor_directions();
  for (std::size_t r = 0; r < H.size(); ++r) {
    const Vector3 v = body * H[r].eta;
    const int k = nearest_direction(v);
    if ((H[static_cast<std::size_t>(k)].eta - v).norm() > kImageTolerance) return false;
    image[r] = k;
  }
  return true;
}

}  // namespace

LatticePoint LatticeSymmetry::apply(const LatticePoint& q) const noexcept {
  LatticePoint p{0, 0, 0};
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 3; ++c) p[r] += lattice[r][c] * q[c];
  return p;
}

const std::vector<LatticeSymmetry>& lattice_rotor_symmetries() {
  static const std::vector<LatticeSymmetry> group = [] {
    const Matrix3 R = standard_to_body();  // lattice_to_body(q) = kCubeEdge R q
    std::vector<LatticeSymmetry> g;
    for (const auto& m : signed_permutations()) {
      LatticeSymmetry s;
      s.lattice = m;
      Matrix3 P;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) P(r, c) = m[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      s.body = R * P * R.transpose();
      s.reflection = P.determinant() < 0.0;
      if (rotor_images(s.body, s.rotor)) g.push_back(s);
    }
    // The identity first: callers take g[0] as "no map".
    const std::array<std::array<int, 3>, 3> identity{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    std::stable_partition(g.begin(), g.end(), [&](const LatticeSymmetry& s) { return s.lattice == identity; });
    if (g.empty() || g.front().lattice != identity)
      throw std::logic_error("lattice_rotor_symmetries: the identity is missing");
    return g;
  }();
  return group;
}

const std::vector<LatticeSymmetry>& vertical_symmetries() {
  static const std::vector<LatticeSymmetry> group = [] {
    std::vector<LatticeSymmetry> g;
    for (const auto& s : lattice_rotor_symmetries())
      if ((s.body * Vector3::UnitZ() - Vector3::UnitZ()).norm() < kImageTolerance) g.push_back(s);
    return g;
  }();
  return group;
}

}  // namespace dodeca::geometry
