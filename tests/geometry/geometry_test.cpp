// Facts of Section II.A and docs/notation.md, each number a test.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "dodeca/geometry/connections.hpp"
#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotation_group.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/status.hpp"

namespace dodeca::geometry {
namespace {

// docs/notation.md quotes these to 6-7 significant digits.
constexpr double kQuoted = 5e-7;

TEST(Dodecahedron, MetricFactsOfDesign) {
  const auto& d = dodecahedron();
  EXPECT_NEAR(kStandardInradius, 1.3763819, kQuoted);
  EXPECT_NEAR(kEdgeLength, 0.898056, kQuoted);
  EXPECT_NEAR(kCircumradius, 1.258409, kQuoted);
  for (const auto& v : d.vertices) EXPECT_NEAR(v.norm(), kCircumradius, 1e-12);
  for (const auto& e : d.edges) EXPECT_NEAR((d.vertices[e[0]] - d.vertices[e[1]]).norm(), kEdgeLength, 1e-12);
  // Inradius 1: every face plane is at distance 1 from the centre.
  for (int f = 0; f < kNumFaces; ++f)
    for (int v : d.faces[f]) EXPECT_NEAR(d.face_normals[f].dot(d.vertices[v]), 1.0, 1e-12);
  // Top vertex on +z.
  EXPECT_NEAR(d.vertices[0].x(), 0.0, 1e-15);
  EXPECT_NEAR(d.vertices[0].y(), 0.0, 1e-15);
  EXPECT_NEAR(d.vertices[0].z(), kCircumradius, 1e-12);
}

TEST(Dodecahedron, TopologyIsThatOfARegularDodecahedron) {
  const auto& d = dodecahedron();
  std::array<int, kNumVertices> degree{};
  for (const auto& e : d.edges) {
    ++degree[e[0]];
    ++degree[e[1]];
  }
  for (int k : degree) EXPECT_EQ(k, 3);
  // Each face is a pentagon whose consecutive vertices are edges; each vertex lies on 3 faces.
  std::array<int, kNumVertices> faces_at{};
  for (const auto& f : d.faces) {
    for (int i = 0; i < 5; ++i) {
      const Vector3 a = d.vertices[f[i]], b = d.vertices[f[(i + 1) % 5]];
      EXPECT_NEAR((a - b).norm(), kEdgeLength, 1e-12);
      ++faces_at[f[i]];
    }
  }
  for (int k : faces_at) EXPECT_EQ(k, 3);
  EXPECT_EQ(kNumVertices - kNumEdges + kNumFaces, 2);  // Euler characteristic
}

TEST(RotationGroup, OrderSixtyClosedProperRotations) {
  const auto& g = rotation_group();
  ASSERT_EQ(g.size(), 60u);  // Fact II.1
  EXPECT_TRUE(g[0].R.isApprox(Matrix3::Identity(), 1e-14));
  for (const auto& x : g) {
    EXPECT_NEAR(x.R.determinant(), 1.0, 1e-12);
    EXPECT_LT((x.R.transpose() * x.R - Matrix3::Identity()).norm(), 1e-12);
    // Inverse is an element, permutation is a bijection consistent with R.
    EXPECT_GE(find_group_element(x.R.transpose()), 0);
    std::set<int> img(x.perm.begin(), x.perm.end());
    EXPECT_EQ(img.size(), 20u);
    for (int i = 0; i < kNumVertices; ++i)
      EXPECT_LT((x.R * dodecahedron().vertices[i] - dodecahedron().vertices[x.perm[i]]).norm(), 1e-12);
  }
  // Closure, checked independently of the builder.
  for (const auto& x : g)
    for (const auto& y : g) EXPECT_GE(find_group_element(x.R * y.R), 0);
  // Distinct elements.
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = i + 1; j < g.size(); ++j) EXPECT_GT((g[i].R - g[j].R).norm(), 1e-6);
}

TEST(RotationGroup, ElementOrdersAreThoseOfTheIcosahedralGroup) {
  // A5: 1 identity, 15 of order 2, 20 of order 3, 24 of order 5.
  std::map<int, int> count;
  for (const auto& x : rotation_group()) {
    Matrix3 p = x.R;
    int k = 1;
    while (!p.isApprox(Matrix3::Identity(), 1e-9) && k < 10) {
      p = p * x.R;
      ++k;
    }
    ++count[k];
  }
  EXPECT_EQ(count[1], 1);
  EXPECT_EQ(count[2], 15);
  EXPECT_EQ(count[3], 20);
  EXPECT_EQ(count[5], 24);
}

TEST(RotorDirections, TiltGroupsAndMultiplicities) {
  const auto& h = rotor_directions();
  ASSERT_EQ(h.size(), 20u);
  const std::array<double, 6> tilts{0.0, 41.8103, 70.5288, 109.4712, 138.1897, 180.0};
  const std::array<int, 6> sizes{1, 3, 6, 6, 3, 1};
  std::array<int, 6> got{};
  for (const auto& d : h) {
    EXPECT_NEAR(d.eta.norm(), 1.0, 1e-14);
    EXPECT_NEAR(d.tilt_deg, tilts[d.tilt_group], 1e-4);
    EXPECT_NEAR(std::acos(d.eta.z()) * 180 / M_PI, d.tilt_deg, 1e-5);
    ++got[d.tilt_group];
    // Each direction is reached by exactly 3 rotations of S^D (Definition II.8).
    EXPECT_EQ(d.rotations.size(), 3u);
    for (int g : d.rotations) EXPECT_LT((rotation_group()[g].R * Vector3::UnitZ() - d.eta).norm(), 1e-12);
  }
  EXPECT_EQ(got, sizes);
  EXPECT_EQ(h[up_direction()].tilt_group, 0);
  EXPECT_EQ(h[down_direction()].tilt_group, 5);
}

TEST(RotorDirections, NearestDirectionAndTiltAzimuth) {
  // docs/configuration.md example: tilt 41.81°, azimuth 7.76° is a direction of H; so is [0.6606, 0.0900, 0.7454].
  double a1 = 0, a2 = 0;
  const int k1 = nearest_direction(direction_from_tilt_azimuth(41.81, 7.76), &a1);
  const int k2 = nearest_direction(Vector3(0.6606, 0.0900, 0.7454), &a2);
  EXPECT_EQ(k1, k2);
  EXPECT_LT(a1, 0.01);
  EXPECT_LT(a2, 0.01);
  EXPECT_EQ(nearest_direction(Vector3(0, 0, 5)), up_direction());
}

TEST(ConnectionCube, TwelveTranslationsOfDesign) {
  const auto& c = connection_cube();
  EXPECT_NE(std::find(c.vertices.begin(), c.vertices.end(), 0), c.vertices.end());  // contains the top vertex
  int horizontal = 0, up = 0, down = 0, along_x = 0;
  for (const auto& t : c.translations) {
    EXPECT_NEAR(t.norm(), 2.054973, kQuoted);
    if (std::abs(t.z()) < 1e-12) {
      ++horizontal;
      along_x += t.x() > 0 && std::abs(t.y()) < 1e-12;
    } else {
      EXPECT_NEAR(std::abs(t.z()), 1.677878, kQuoted);  // layer spacing
      (t.z() > 0 ? up : down)++;
    }
  }
  EXPECT_EQ(horizontal, 6);
  EXPECT_EQ(up, 3);
  EXPECT_EQ(down, 3);
  EXPECT_EQ(along_x, 1);
  // Each cube vertex is used by 3 connections; each face of D carries exactly one cube edge.
  std::map<int, int> uses;
  std::set<int> faces;
  for (int e = 0; e < kNumCubeEdges; ++e) {
    ++uses[c.edges[e][0]];
    ++uses[c.edges[e][1]];
    faces.insert(c.edge_face[e]);
  }
  for (auto [v, k] : uses) EXPECT_EQ(k, 3);
  EXPECT_EQ(faces.size(), 12u);
}

TEST(Connections, ThirtySixHundred) {
  const auto all = all_connections();
  EXPECT_EQ(all.size(), 3600u);  // 60 rotations × 12 faces × 5 pairs
  std::set<std::array<int, 2>> pairs;
  for (const auto& c : all) {
    pairs.insert({c.g, c.h});
    // Non-adjacent vertices of a face are at the pentagon diagonal φ·edge.
    EXPECT_NEAR((dodecahedron().vertices[c.g] - dodecahedron().vertices[c.h]).norm(), kPhi * kEdgeLength, 1e-12);
  }
  EXPECT_EQ(pairs.size(), 60u);  // 12 faces × 5 diagonals, each in exactly one face
}

TEST(Connections, ConnectedModulesShareExactlyTheJointsGandH) {
  // For each cube edge {g, h}, a module translated by g + h shares exactly g and h with the original.
  const auto& d = dodecahedron();
  const auto& c = connection_cube();
  for (int e = 0; e < kNumCubeEdges; ++e) {
    const Vector3 t = c.translations[e];
    std::set<int> shared;
    for (int i = 0; i < kNumVertices; ++i) {
      const int j = find_vertex(d.vertices[i] + t, 1e-9);
      if (j >= 0) shared.insert(j);
    }
    EXPECT_EQ(shared, (std::set<int>{c.edges[e][0], c.edges[e][1]}));
  }
}

TEST(Lattice, NeighboursAreTheConnectionTranslations) {
  std::set<std::array<long, 3>> a, b;
  auto key = [](const Vector3& v) {
    return std::array<long, 3>{std::lround(v.x() * 1e6), std::lround(v.y() * 1e6), std::lround(v.z() * 1e6)};
  };
  for (const auto& q : neighbour_offsets()) {
    EXPECT_TRUE(is_lattice_point(q));
    a.insert(key(lattice_to_body(q)));
  }
  for (const auto& t : connection_translations()) b.insert(key(t));
  EXPECT_EQ(a, b);
  EXPECT_NEAR(kCubeEdge, 1.4530851, kQuoted);
  EXPECT_NEAR(kNeighbourDistance, 2.054973, kQuoted);
  EXPECT_NEAR(kLayerSpacing, 1.677878, kQuoted);
  EXPECT_EQ(layer_of({1, 1, 0}), 1);
  EXPECT_EQ(layer_of({-1, -1, 0}), -1);
  EXPECT_NEAR(lattice_to_body({1, 1, 0}).z(), kLayerSpacing, 1e-12);
}

TEST(Lattice, TetraQuadBottomAzimuths) {
  // docs/notation.md: the tetrahedron's three bottom modules sit at azimuths 270°, 30°, 150°.
  for (auto [q, az] : {std::pair{LatticePoint{-1, -1, 0}, 270.0}, std::pair{LatticePoint{0, -1, -1}, 30.0},
                       std::pair{LatticePoint{-1, 0, -1}, 150.0}}) {
    const Vector3 p = lattice_to_body(q);
    double a = std::atan2(p.y(), p.x()) * 180 / M_PI;
    if (a < 0) a += 360;
    EXPECT_NEAR(a, az, 1e-9);
  }
}

TEST(Lattice, RoundTripAndRejectOffLattice) {
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k = -3; k <= 3; ++k) {
        const LatticePoint q{i, j, k};
        if (!is_lattice_point(q)) continue;
        EXPECT_EQ(body_to_lattice(lattice_to_body(q), 1e-9, "p"), q);
      }
  EXPECT_THROW((void)body_to_lattice(Vector3(0.3, 0, 0), 1e-9, "p"), std::invalid_argument);
}

TEST(Lattice, DistinctLatticePointsNeverOverlap) {
  // Remark after Fact II.4: frames at distinct lattice points do not intersect. Two convex
  // dodecahedra are disjoint in interior iff some face plane of one separates them; check that a
  // separating plane exists (or they only touch) for every lattice offset within reach.
  const auto& d = dodecahedron();
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k = -3; k <= 3; ++k) {
        const LatticePoint q{i, j, k};
        if (!is_lattice_point(q) || (i == 0 && j == 0 && k == 0)) continue;
        const Vector3 t = lattice_to_body(q);
        if (t.norm() > 2 * kCircumradius) continue;  // bounding spheres apart
        bool separated = false;
        for (const auto& n : d.face_normals) {
          // Every vertex of the translated copy on or beyond the plane n·x = 1.
          double minv = 1e9;
          for (const auto& v : d.vertices) minv = std::min(minv, n.dot(v + t));
          if (minv >= 1.0 - 1e-9) separated = true;
        }
        EXPECT_TRUE(separated) << "offset " << i << "," << j << "," << k;
      }
}

TEST(Lattice, Rotation120IsASymmetry) {
  const Matrix3 Rz = Eigen::AngleAxisd(2 * M_PI / 3, Vector3::UnitZ()).toRotationMatrix();
  EXPECT_GE(find_group_element(Rz), 0);
  for (const auto& q : neighbour_offsets())
    EXPECT_LT((lattice_to_body(rotate_120_about_z(q)) - Rz * lattice_to_body(q)).norm(), 1e-12);
}

TEST(RotorDirections, Rotation120MapsHToItself) {
  // The rotor map is the same rotation as the lattice map (exactly onto a direction of H), a
  // permutation of order 3 that fixes up and down and keeps every tilt.
  const Matrix3 Rz = Eigen::AngleAxisd(2 * M_PI / 3, Vector3::UnitZ()).toRotationMatrix();
  const auto& H = rotor_directions();
  std::vector<int> hit(H.size(), 0);
  for (const auto& d : H) {
    const int r = rotate_rotor_120_about_z(d.index);
    EXPECT_LT((H[static_cast<std::size_t>(r)].eta - Rz * d.eta).norm(), 1e-12) << d.index;
    EXPECT_EQ(H[static_cast<std::size_t>(r)].tilt_group, d.tilt_group);
    EXPECT_EQ(rotate_rotor_120_about_z(rotate_rotor_120_about_z(r)), d.index);
    ++hit[static_cast<std::size_t>(r)];
  }
  for (int h : hit) EXPECT_EQ(h, 1);
  EXPECT_EQ(rotate_rotor_120_about_z(up_direction()), up_direction());
  EXPECT_EQ(rotate_rotor_120_about_z(down_direction()), down_direction());
  EXPECT_THROW((void)rotate_rotor_120_about_z(20), InputError);
}

}  // namespace
}  // namespace dodeca::geometry
