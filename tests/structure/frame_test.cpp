// Frame of a configuration (Definitions IV.1–IV.3) and frame validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "dodeca/config/builtins.hpp"
#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/status.hpp"
#include "dodeca/structure/frame.hpp"

namespace dodeca::structure {
namespace {

/// Independent count of distinct module vertices: O(N²) comparison, no hashing.
int brute_force_joint_count(const Configuration& c) {
  std::vector<Vector3> pts;
  for (int i = 0; i < c.size(); ++i)
    for (const auto& v : geometry::dodecahedron().vertices) {
      const Vector3 p = c.position(i) + v;
      if (std::none_of(pts.begin(), pts.end(), [&](const Vector3& q) { return (q - p).norm() < 1e-6; })) pts.push_back(p);
    }
  return static_cast<int>(pts.size());
}

class BuiltinFrames : public ::testing::TestWithParam<std::string> {};

TEST_P(BuiltinFrames, JointsMembersAndSharedJoints) {
  const Configuration c = builtin(GetParam());
  const Frame f = build_frame(c);
  EXPECT_EQ(f.num_members(), 30 * c.size());  // Definition IV.2: n^mb = 30 n
  EXPECT_EQ(f.num_joints(), brute_force_joint_count(c));
  EXPECT_LE(f.num_joints(), 20 * c.size());
  EXPECT_DOUBLE_EQ(f.length_unit_m, c.params().inradius_m);
  for (int i = 0; i < f.num_members(); ++i) EXPECT_NEAR(f.member_length(i), geometry::kEdgeLength, 1e-12);
  // Connected modules share exactly 2 joints, others none (docs/notation.md).
  for (int a = 0; a < c.size(); ++a)
    for (int b = a + 1; b < c.size(); ++b) {
      std::set<int> ja(f.module_joints[a].begin(), f.module_joints[a].end());
      int shared = 0;
      for (int j : f.module_joints[b]) shared += static_cast<int>(ja.count(j));
      const bool nb = geometry::are_neighbours(c.modules()[a].lattice, c.modules()[b].lattice);
      EXPECT_EQ(shared, nb ? 2 : 0) << "modules " << a << ", " << b;
    }
  EXPECT_NO_THROW(validate_frame(f, 1e-9));
}

INSTANTIATE_TEST_SUITE_P(All, BuiltinFrames,
                         ::testing::Values("quadrotor", "hexarotor", "tetra-quad", "tetra-deca", "tetra-hexadeca",
                                           "array-4x4", "omni-12"));

TEST(Frame, RotorOrientationDoesNotChangeTheFrame) {
  const Configuration a = builtin("hexarotor");
  const Configuration b = builtin("hexarotor-6dof");  // same ring, tilted rotors
  const Frame fa = build_frame(a), fb = build_frame(b);
  ASSERT_EQ(fa.num_joints(), fb.num_joints());
  for (int j = 0; j < fa.num_joints(); ++j) EXPECT_LE((fa.joints[j] - fb.joints[j]).norm(), 1e-12);
  EXPECT_EQ(fa.members, fb.members);
}

TEST(Frame, QuadrotorCounts) {
  // 2×2 rhombus: 5 connected pairs (10 pair-shares) with two joints common to three modules
  // (one per triangle of the rhombus): 80 − 8 = 72 joints.
  const Frame f = build_frame(builtin("quadrotor"));
  EXPECT_EQ(f.num_joints(), 72);
  EXPECT_EQ(f.num_members(), 120);
}

TEST(Frame, InvalidOptionsAndFrames) {
  FrameOptions o;
  o.merge_tolerance = 0.5;
  EXPECT_EQ(o.validate(), "frame.merge_tolerance: must be in (0, 0.1) inradius units, got 0.5");
  Frame f;
  f.joints = {{0, 0, 0}, {1, 0, 0}, {5, 0, 0}, {6, 0, 0}};
  f.members = {{0, 1}, {2, 3}};
  try {
    validate_frame(f, 1e-9);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "frame: disconnected, 2 components (2 joints incl. joint 0; 2 joints incl. joint 2)");
  }
  f.members = {{0, 1}, {1, 4}};
  try {
    validate_frame(f, 1e-9);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "frame.members[1]: joint index 4 out of range [0, 3]");
  }
  f.members = {{0, 1}, {1, 1}};
  try {
    validate_frame(f, 1e-9);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "frame.members[1]: joins joint 1 to itself");
  }
  f.joints = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1e-12}};
  f.members = {{0, 1}, {0, 2}};
  try {
    validate_frame(f, 1e-9);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "frame.joints[2]: coincides with joint 1 (merge them)");
  }
}

}  // namespace
}  // namespace dodeca::structure
