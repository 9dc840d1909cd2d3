// The symmetry group of Program V.1 (lattice_symmetry.hpp), computed from the lattice, H and +z.

#include <gtest/gtest.h>

#include <set>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/lattice_symmetry.hpp"
#include "dodeca/geometry/rotor_directions.hpp"

namespace dodeca::geometry {
namespace {

/// Every map of the group is orthogonal, maps lattice points to lattice points (as the body-frame
/// matrix does), the neighbour offsets to themselves and H to H as a permutation.
void expect_symmetry(const LatticeSymmetry& g) {
  EXPECT_LT((g.body * g.body.transpose() - Matrix3::Identity()).norm(), 1e-12);
  EXPECT_EQ(g.reflection, g.body.determinant() < 0.0);
  std::set<LatticePoint> offsets(neighbour_offsets().begin(), neighbour_offsets().end());
  for (const auto& d : neighbour_offsets()) {
    EXPECT_TRUE(offsets.count(g.apply(d)));
    EXPECT_LT((lattice_to_body(g.apply(d)) - g.body * lattice_to_body(d)).norm(), 1e-12);
  }
  std::set<int> images;
  for (const auto& d : rotor_directions()) {
    const int r = g.rotor[static_cast<std::size_t>(d.index)];
    EXPECT_LT((rotor_directions()[static_cast<std::size_t>(r)].eta - g.body * d.eta).norm(), 1e-9);
    images.insert(r);
  }
  EXPECT_EQ(images.size(), static_cast<std::size_t>(kNumDirections));
}

TEST(LatticeSymmetry, LatticeAndRotorsShareThePyritohedralGroup) {
  // O_h (48) meets the dodecahedron's I_h (120) in T_h: 12 rotations and 12 improper maps.
  const auto& g = lattice_rotor_symmetries();
  ASSERT_EQ(g.size(), 24u);
  EXPECT_TRUE(g.front().body.isIdentity(1e-12));
  int reflections = 0;
  for (const auto& s : g) {
    expect_symmetry(s);
    reflections += s.reflection;
  }
  EXPECT_EQ(reflections, 12);
  // Closed under composition.
  for (const auto& a : g)
    for (const auto& b : g) {
      bool found = false;
      for (const auto& c : g) found = found || (c.body - a.body * b.body).norm() < 1e-12;
      EXPECT_TRUE(found);
    }
}

TEST(LatticeSymmetry, TheVerticalGroupIsTheThreeRotationsAboutZ) {
  const auto& g = vertical_symmetries();
  ASSERT_EQ(g.size(), 3u);
  for (const auto& s : g) {
    expect_symmetry(s);
    EXPECT_FALSE(s.reflection);  // no mirror of T_h contains +z: spins never swap
    EXPECT_LT((s.body * Vector3::UnitZ() - Vector3::UnitZ()).norm(), 1e-12);
  }
  // The 120° rotation of lattice.hpp and rotor_directions.hpp is one of them.
  bool has_120 = false;
  for (const auto& s : g) {
    bool same = true;
    for (const auto& d : neighbour_offsets()) same = same && s.apply(d) == rotate_120_about_z(d);
    for (int r = 0; r < kNumDirections; ++r) same = same && s.rotor[static_cast<std::size_t>(r)] == rotate_rotor_120_about_z(r);
    has_120 = has_120 || same;
  }
  EXPECT_TRUE(has_120);
  // The lattice alone has mirrors through +z (e.g. i <-> j); they are excluded because they do not map H to H.
  const LatticeSymmetry swap{{{{0, 1, 0}, {1, 0, 0}, {0, 0, 1}}}};
  EXPECT_EQ(swap.apply({1, 0, 1}), (LatticePoint{0, 1, 1}));
  for (const auto& s : lattice_rotor_symmetries()) EXPECT_NE(s.lattice, swap.lattice);
}

}  // namespace
}  // namespace dodeca::geometry
