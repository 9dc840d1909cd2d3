#include "dodeca/geometry/connections.hpp"

#include <cmath>
#include <stdexcept>

#include "dodeca/tolerances.hpp"

namespace dodeca::geometry {
namespace {

bool is_edge(int a, int b) {
  for (const auto& e : dodecahedron().edges)
    if ((e[0] == a && e[1] == b) || (e[0] == b && e[1] == a)) return true;
  return false;
}

int face_containing(int a, int b) {
  const auto& faces = dodecahedron().faces;
  for (int f = 0; f < kNumFaces; ++f) {
    bool ha = false, hb = false;
    for (int v : faces[static_cast<std::size_t>(f)]) {
      ha = ha || v == a;
      hb = hb || v == b;
    }
    if (ha && hb) return f;
  }
  return -1;
}

ConnectionCube build_cube() {
  const auto& d = dodecahedron();
  ConnectionCube c{};
  int k = 0;
  // Fact II.2: the cube is the image of the standard (±1,±1,±1), i.e. vertices 0..7 by construction.
  for (int i = 0; i < kNumVertices; ++i) {
    const Vector3& s = d.standard_vertices[i];
    if (std::abs(std::abs(s.x()) - 1) < tol::kGeometry && std::abs(std::abs(s.y()) - 1) < tol::kGeometry &&
        std::abs(std::abs(s.z()) - 1) < tol::kGeometry)
      c.vertices[k++] = i;
  }
  if (k != kNumCubeVertices) throw std::logic_error("connection cube: expected 8 vertices");
  int e = 0;
  const double cube_edge = 2.0 / kStandardInradius;
  for (int a = 0; a < kNumCubeVertices; ++a)
    for (int b = a + 1; b < kNumCubeVertices; ++b) {
      const int va = c.vertices[a], vb = c.vertices[b];
      if (std::abs((d.vertices[va] - d.vertices[vb]).norm() - cube_edge) > tol::kGeometry) continue;
      // Fact II.2: a cube edge is not an edge of D and lies in a face of D.
      if (is_edge(va, vb)) throw std::logic_error("connection cube: cube edge is an edge of D");
      const int f = face_containing(va, vb);
      if (f < 0) throw std::logic_error("connection cube: cube edge not in a face of D");
      c.edges[e] = {va, vb};
      c.edge_face[e] = f;
      c.translations[e] = d.vertices[va] + d.vertices[vb];
      ++e;
    }
  if (e != kNumCubeEdges) throw std::logic_error("connection cube: expected 12 edges");
  return c;
}

}  // namespace

const ConnectionCube& connection_cube() {
  static const ConnectionCube c = build_cube();
  return c;
}

const std::array<Vector3, kNumCubeEdges>& connection_translations() { return connection_cube().translations; }

std::vector<Connection> all_connections() {
  const auto& d = dodecahedron();
  std::vector<Connection> out;
  out.reserve(kNumConnections);
  for (int r = 0; r < kGroupOrder; ++r)
    for (const auto& face : d.faces)
      for (int i = 0; i < 5; ++i) {
        // Non-adjacent pairs of a pentagon: vertex i with vertex i + 2 (cyclic), 5 pairs per face.
        int g = face[static_cast<std::size_t>(i)], h = face[static_cast<std::size_t>((i + 2) % 5)];
        if (g > h) std::swap(g, h);
        out.push_back({r, g, h, d.vertices[g] + d.vertices[h]});
      }
  return out;
}

}  // namespace dodeca::geometry
