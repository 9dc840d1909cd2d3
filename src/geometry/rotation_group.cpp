#include "dodeca/geometry/rotation_group.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "dodeca/tolerances.hpp"

namespace dodeca::geometry {
namespace {

bool same(const Matrix3& a, const Matrix3& b) { return (a - b).cwiseAbs().maxCoeff() < tol::kGeometry; }

// Vertex permutation of R, or throws if R does not map V^D to itself.
std::array<int, kNumVertices> permutation_of(const Matrix3& R) {
  const auto& d = dodecahedron();
  std::array<int, kNumVertices> perm{};
  for (int i = 0; i < kNumVertices; ++i) {
    perm[i] = find_vertex(R * d.vertices[i], tol::kGeometry);
    if (perm[i] < 0) throw std::logic_error("rotation group: generator does not preserve V^D");
  }
  return perm;
}

std::vector<GroupElement> build() {
  const auto& d = dodecahedron();
  // Generators: 120° about the vertex axis e_z (vertex 0) and 72° about a face normal.
  const Matrix3 a = Eigen::AngleAxisd(2.0 * M_PI / 3.0, Vector3::UnitZ()).toRotationMatrix();
  const Matrix3 b = Eigen::AngleAxisd(2.0 * M_PI / 5.0, d.face_normals[0]).toRotationMatrix();
  std::vector<Matrix3> elems{Matrix3::Identity()};
  // Closure by breadth-first multiplication with the generators.
  for (std::size_t k = 0; k < elems.size(); ++k) {
    for (const Matrix3& g : {a, b}) {
      const Matrix3 c = g * elems[k];
      bool known = false;
      for (const auto& e : elems) known = known || same(e, c);
      if (!known) elems.push_back(c);
      if (elems.size() > static_cast<std::size_t>(kGroupOrder))
        throw std::logic_error("rotation group: more than 60 elements generated");
    }
  }
  if (elems.size() != static_cast<std::size_t>(kGroupOrder))
    throw std::logic_error("rotation group: order " + std::to_string(elems.size()) + ", expected 60");
  std::vector<GroupElement> group;
  group.reserve(elems.size());
  for (const auto& R : elems) {
    if ((R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff() > tol::kRotation ||
        std::abs(R.determinant() - 1.0) > tol::kRotation)
      throw std::logic_error("rotation group: element is not a proper rotation");
    group.push_back({R, permutation_of(R)});
  }
  // Closure check: every product is an element.
  for (const auto& x : group)
    for (const auto& y : group) {
      bool found = false;
      const Matrix3 p = x.R * y.R;
      for (const auto& z : group) found = found || same(z.R, p);
      if (!found) throw std::logic_error("rotation group: not closed under multiplication");
    }
  return group;
}

}  // namespace

const std::vector<GroupElement>& rotation_group() {
  static const std::vector<GroupElement> g = build();
  return g;
}

int find_group_element(const Matrix3& R) {
  const auto& g = rotation_group();
  for (int i = 0; i < kGroupOrder; ++i)
    if (same(g[static_cast<std::size_t>(i)].R, R)) return i;
  return -1;
}

}  // namespace dodeca::geometry
