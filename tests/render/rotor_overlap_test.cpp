// Rotor-disc overlap in the top view (fig. 17, Section VI.C): closed form, an independent grid
// estimate from the disc's implicit definition, invariances, and the built-ins.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "dodeca/config/builtins.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/render/rotor_overlap.hpp"
#include "dodeca/status.hpp"

namespace dodeca::render {
namespace {

using geometry::kNeighbourDistance;

/// Relative error of the inscribed 1024-gon's area, (2π/n)²/6 ≈ 6.3e-6, with a safety factor.
constexpr double kPolygonRelTol = 5e-5;
/// Grid estimate: 800 × 800 midpoint samples of a box of side ~4r; the boundary cells give a
/// relative error of order perimeter · h / area ≈ 1e-2 at worst for thin lenses, so 3e-2 relative
/// plus 2e-3 of a disc area absolute.
constexpr int kGrid = 800;
/// Round-off of a product of O(1) doubles.
constexpr double kRoundOff = 1e-12;
constexpr double kGridRelTol = 3e-2;
constexpr double kGridAbsTol = 2e-3;

Configuration two_horizontal_neighbours(int rotor_a, int rotor_b) {
  return Configuration::create("pair",
                               {ModuleSpec{{0, 0, 0}, rotor_a, Spin::kCW}, ModuleSpec{{1, -1, 0}, rotor_b, Spin::kCCW}},
                               module_preset("prototype"));
}

/// Area of the lens of two circles of radius r at distance d (closed form).
double lens_area(double r, double d) {
  if (d >= 2.0 * r) return 0.0;
  return 2.0 * r * r * std::acos(d / (2.0 * r)) - 0.5 * d * std::sqrt(4.0 * r * r - d * d);
}

/// Is the top-view point (x, y) inside the projection of disc i? Independent of the polygon route:
/// the vertical through (x, y) meets the disc's plane at one point (η_z ≠ 0 for every η ∈ H);
/// it projects into the disc iff that point is within r of the centre.
bool inside_projected_disc(const Configuration& c, int i, double r, double x, double y) {
  const Vector3& p = c.position(i);
  const Vector3& n = c.rotor(i);
  const double dx = x - p.x(), dy = y - p.y();
  const double dz = -(n.x() * dx + n.y() * dy) / n.z();
  return dx * dx + dy * dy + dz * dz <= r * r;
}

/// Grid estimate of area(E_i ∩ E_j) in inradius units².
double grid_overlap_area(const Configuration& c, int i, int j, double r) {
  const Vector3 a = c.position(i), b = c.position(j);
  const double x0 = std::min(a.x(), b.x()) - r, x1 = std::max(a.x(), b.x()) + r;
  const double y0 = std::min(a.y(), b.y()) - r, y1 = std::max(a.y(), b.y()) + r;
  const double hx = (x1 - x0) / kGrid, hy = (y1 - y0) / kGrid;
  long count = 0;
  for (int u = 0; u < kGrid; ++u) {
    for (int v = 0; v < kGrid; ++v) {
      const double x = x0 + (u + 0.5) * hx, y = y0 + (v + 0.5) * hy;
      if (inside_projected_disc(c, i, r, x, y) && inside_projected_disc(c, j, r, x, y)) ++count;
    }
  }
  return static_cast<double>(count) * hx * hy;
}

class LensCase : public ::testing::TestWithParam<double> {};

TEST_P(LensCase, CoplanarEqualCirclesGiveTheLensArea) {
  const double t = GetParam();  // d / (2r)
  const Configuration c = two_horizontal_neighbours(geometry::up_direction(), geometry::up_direction());
  const double r = kNeighbourDistance / (2.0 * t);
  OverlapOptions o;
  o.propeller_radius_m = r * c.params().inradius_m;
  const auto ov = rotor_overlaps(c, o);
  ASSERT_EQ(ov.size(), 1u);
  EXPECT_EQ(ov[0].i, 0);
  EXPECT_EQ(ov[0].j, 1);
  const double lens = lens_area(r, kNeighbourDistance);
  // The inscribed n-gons lose at most a strip of width r (1 − cos(π/n)) along the lens boundary
  // (two arcs of length 2r acos(t)); the disc areas are low by a relative kPolygonRelTol.
  const double strip = 4.0 * r * std::acos(t) * r * (1.0 - std::cos(std::numbers::pi / o.segments));
  const double exact = lens / (std::numbers::pi * r * r);
  EXPECT_NEAR(ov[0].fraction, exact, strip / (std::numbers::pi * r * r) + kPolygonRelTol * exact);
  const double m2 = c.params().inradius_m * c.params().inradius_m;
  EXPECT_NEAR(ov[0].area_m2, lens * m2, strip * m2);
  EXPECT_DOUBLE_EQ(ov[0].height_difference_m, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Distances, LensCase, ::testing::Values(0.2, 0.5, 0.8, 0.95, 0.995));

TEST(RotorOverlap, PrototypeDiscsOfHorizontalNeighboursJustMiss) {
  // 2r = 0.393 m < neighbour distance 2.054973 · 0.193 m = 0.3966 m: a 39.3 cm propeller fits.
  const Configuration c = two_horizontal_neighbours(geometry::up_direction(), geometry::up_direction());
  EXPECT_LT(2.0 * rotor_disc_radius(c), kNeighbourDistance);
  EXPECT_TRUE(rotor_overlaps(c).empty());
}

TEST(RotorOverlap, TiltedDiscsMatchAnIndependentGridEstimate) {
  // Two tilted rotors at horizontal neighbours, with a larger propeller so that they overlap.
  const auto& H = geometry::rotor_directions();
  int tilted = -1;
  for (const auto& h : H) {
    if (h.tilt_group == 1) tilted = h.index;  // 41.81°
  }
  ASSERT_GE(tilted, 0);
  const Configuration c = two_horizontal_neighbours(tilted, geometry::up_direction());
  OverlapOptions o;
  o.propeller_radius_m = 0.3;
  const double r = rotor_disc_radius(c, o.propeller_radius_m);
  const auto ov = rotor_overlaps(c, o);
  const double grid = grid_overlap_area(c, 0, 1, r);
  const double smaller = std::numbers::pi * r * r * std::min(std::abs(c.rotor(0).z()), std::abs(c.rotor(1).z()));
  ASSERT_GT(grid, 0.0);
  ASSERT_EQ(ov.size(), 1u);
  EXPECT_NEAR(ov[0].fraction, grid / smaller, kGridRelTol * grid / smaller + kGridAbsTol);
}

TEST(RotorOverlap, QuadrotorHasNone) { EXPECT_TRUE(rotor_overlaps(builtin("quadrotor")).empty()); }

class BuiltinOverlaps : public ::testing::TestWithParam<std::string> {};

TEST_P(BuiltinOverlaps, PairsAndFractionsMatchTheGridEstimate) {
  const Configuration c = builtin(GetParam());
  const double r = rotor_disc_radius(c);
  const auto ov = rotor_overlaps(c);
  std::set<std::pair<int, int>> reported;
  for (const auto& o : ov) reported.insert({o.i, o.j});
  for (int i = 0; i < c.size(); ++i) {
    for (int j = i + 1; j < c.size(); ++j) {
      const Vector3 d = c.position(j) - c.position(i);
      if (std::hypot(d.x(), d.y()) >= 2.0 * r) {
        EXPECT_FALSE(reported.count({i, j})) << i << "," << j;
        continue;
      }
      const double grid = grid_overlap_area(c, i, j, r);
      const double smaller =
          std::numbers::pi * r * r * std::min(std::abs(c.rotor(i).z()), std::abs(c.rotor(j).z()));
      const auto it = std::find_if(ov.begin(), ov.end(), [&](const RotorOverlap& o) { return o.i == i && o.j == j; });
      const double fraction = it == ov.end() ? 0.0 : it->fraction;
      EXPECT_NEAR(fraction, grid / smaller, kGridRelTol * grid / smaller + kGridAbsTol) << GetParam() << " " << i << "," << j;
      if (it != ov.end()) {
        EXPECT_NEAR(it->height_difference_m, d.z() * c.params().inradius_m, kRoundOff);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Builtins, BuiltinOverlaps,
                         ::testing::Values("quadrotor", "hexarotor", "hexarotor-6dof", "tetra-quad", "tetra-deca"));

TEST(RotorOverlap, TetraQuadOverlapsAreBetweenLayers) {
  // Section VI.C / fig. 17: "some overlap between rotors at different heights occurs".
  const Configuration c = builtin("tetra-quad");
  const auto ov = rotor_overlaps(c);
  EXPECT_FALSE(ov.empty());
  for (const auto& o : ov) EXPECT_NE(c.layer(o.i), c.layer(o.j)) << o.i << "," << o.j;
}

TEST(RotorOverlap, InvariantUnderLatticeTranslationAndThe120DegreeRotation) {
  const Configuration c = builtin("tetra-quad");
  const auto base = rotor_overlaps(c);
  const auto moved = rotor_overlaps(c.translated({2, 0, 0}));
  ASSERT_EQ(moved.size(), base.size());
  for (std::size_t k = 0; k < base.size(); ++k) {
    EXPECT_EQ(moved[k].i, base[k].i);
    EXPECT_EQ(moved[k].j, base[k].j);
    EXPECT_NEAR(moved[k].fraction, base[k].fraction, kPolygonRelTol * base[k].fraction);
  }
  // The rotation about z preserves the top view up to a rotation: same multiset of fractions.
  const auto rot = rotor_overlaps(c.rotated_120());
  ASSERT_EQ(rot.size(), base.size());
  std::vector<double> a, b;
  for (const auto& o : base) a.push_back(o.fraction);
  for (const auto& o : rot) b.push_back(o.fraction);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  // Rotating the rim polygons changes the inscribed polygons slightly: polygon-level tolerance.
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], kPolygonRelTol * a[k]);
}

TEST(ConvexIntersection, SquaresAndOrientation) {
  const std::vector<Vector2> a{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const std::vector<Vector2> b_cw{{1, 1}, {1, 3}, {3, 3}, {3, 1}};  // clockwise input is accepted
  const auto i = convex_intersection(a, b_cw);
  EXPECT_NEAR(signed_area(i), 1.0, kRoundOff);
  EXPECT_TRUE(convex_intersection(a, {{5, 5}, {6, 5}, {6, 6}}).empty());
  EXPECT_NEAR(signed_area(b_cw), -4.0, kRoundOff);
}

TEST(RotorOverlap, ProjectedDiscAreaIsPiRSquaredTimesCosTilt) {
  const Configuration c = builtin("hexarotor-6dof");
  const double r = rotor_disc_radius(c);
  for (int i = 0; i < c.size(); ++i) {
    std::vector<Vector2> e;
    for (const Vector3& q : rotor_disc_rim(c, i, r, 1024)) e.emplace_back(q.x(), q.y());
    const double expected = std::numbers::pi * r * r * std::abs(c.rotor(i).z());
    EXPECT_NEAR(std::abs(signed_area(e)), expected, kPolygonRelTol * expected) << i;
  }
}

TEST(RotorOverlap, BadOptionsNameTheField) {
  const Configuration c = builtin("quadrotor");
  OverlapOptions o;
  o.segments = 4;
  try {
    (void)rotor_overlaps(c, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "segments: must be >= 8, got 4");
  }
  o = OverlapOptions{};
  o.propeller_radius_m = -1.0;
  try {
    (void)rotor_overlaps(c, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "propeller_radius_m: must be a positive finite number, got -1.000000");
  }
  try {
    (void)rotor_disc_rim(c, 7, 1.0, 16);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "module index: must be in [0, 3], got 7");
  }
}

}  // namespace
}  // namespace dodeca::render
