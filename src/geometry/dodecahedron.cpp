#include "dodeca/geometry/dodecahedron.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "dodeca/tolerances.hpp"

namespace dodeca::geometry {
namespace {

// Standard vertices (±1,±1,±1), (0,±1/φ,±φ), (±1/φ,±φ,0), (±φ,0,±1/φ), with (1,1,1) first so that
// vertex 0 is the top vertex after rotation.
std::array<Vector3, kNumVertices> standard_vertices() {
  std::array<Vector3, kNumVertices> v;
  int k = 0;
  for (int sx : {1, -1})
    for (int sy : {1, -1})
      for (int sz : {1, -1}) v[k++] = Vector3(sx, sy, sz);
  const double a = 1.0 / kPhi;
  const double b = kPhi;
  for (int s1 : {1, -1})
    for (int s2 : {1, -1}) {
      v[k++] = Vector3(0, s1 * a, s2 * b);
      v[k++] = Vector3(s1 * a, s2 * b, 0);
      v[k++] = Vector3(s1 * b, 0, s2 * a);
    }
  return v;
}

Dodecahedron build() {
  Dodecahedron d;
  d.standard_vertices = standard_vertices();
  const Matrix3 R_BS = standard_to_body();
  for (int i = 0; i < kNumVertices; ++i) d.vertices[i] = R_BS * d.standard_vertices[i] / kStandardInradius;

  // Edges: pairs at the edge length.
  int ne = 0;
  for (int i = 0; i < kNumVertices; ++i)
    for (int j = i + 1; j < kNumVertices; ++j)
      if (std::abs((d.vertices[i] - d.vertices[j]).norm() - kEdgeLength) < tol::kGeometry) {
        if (ne == kNumEdges) throw std::logic_error("dodecahedron: more than 30 edges");
        d.edges[ne++] = {i, j};
      }
  if (ne != kNumEdges) throw std::logic_error("dodecahedron: found " + std::to_string(ne) + " edges, expected 30");

  // Faces: the 12 directions of the icosahedron (face normals) are those of the 5 vertices at
  // maximal height along the normal. Collect faces as vertex sets at distance 1 (inradius) along
  // their normal: for each edge pair of adjacent edges the plane through 3 consecutive vertices.
  int nf = 0;
  std::vector<std::array<int, 5>> found;
  for (int a = 0; a < kNumVertices && nf < kNumFaces; ++a) {
    for (const auto& e1 : d.edges) {
      if (e1[0] != a && e1[1] != a) continue;
      const int b = e1[0] == a ? e1[1] : e1[0];
      for (const auto& e2 : d.edges) {
        if (e2[0] != a && e2[1] != a) continue;
        const int c = e2[0] == a ? e2[1] : e2[0];
        if (c <= b) continue;
        Vector3 n = (d.vertices[b] - d.vertices[a]).cross(d.vertices[c] - d.vertices[a]).normalized();
        if (n.dot(d.vertices[a]) < 0) n = -n;
        std::vector<int> on;
        for (int v = 0; v < kNumVertices; ++v)
          if (std::abs(n.dot(d.vertices[v]) - 1.0) < tol::kGeometry) on.push_back(v);
        if (on.size() != 5) continue;
        std::array<int, 5> f;
        std::copy(on.begin(), on.end(), f.begin());
        if (std::find(found.begin(), found.end(), f) != found.end()) continue;
        found.push_back(f);
        // Order cyclically around the normal.
        const Vector3 centre = n;
        const Vector3 u = (d.vertices[f[0]] - centre).normalized();
        const Vector3 w = n.cross(u);
        std::sort(f.begin(), f.end(), [&](int p, int q) {
          const Vector3 dp = d.vertices[p] - centre, dq = d.vertices[q] - centre;
          return std::atan2(dp.dot(w), dp.dot(u)) < std::atan2(dq.dot(w), dq.dot(u));
        });
        d.faces[nf] = f;
        d.face_normals[nf] = n;
        ++nf;
      }
    }
  }
  if (nf != kNumFaces) throw std::logic_error("dodecahedron: found " + std::to_string(nf) + " faces, expected 12");
  return d;
}

}  // namespace

Matrix3 standard_to_body() {
  Matrix3 R;
  R.row(0) = Vector3(1, -1, 0) / std::sqrt(2.0);
  R.row(1) = Vector3(1, 1, -2) / std::sqrt(6.0);
  R.row(2) = Vector3(1, 1, 1) / std::sqrt(3.0);
  return R;
}

const Dodecahedron& dodecahedron() {
  static const Dodecahedron d = build();
  return d;
}

int find_vertex(const Vector3& p, double tol) {
  const auto& d = dodecahedron();
  for (int i = 0; i < kNumVertices; ++i)
    if ((d.vertices[i] - p).norm() < tol) return i;
  return -1;
}

}  // namespace dodeca::geometry
