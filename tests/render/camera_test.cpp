// Projection maths of the orthographic cameras (camera.hpp, docs/render.md).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dodeca/render/camera.hpp"
#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::render {
namespace {

constexpr double kTight = 1e-12;  // exact trigonometry of 0°/90° angles, round-off only

class AllViews : public ::testing::TestWithParam<View> {};

TEST_P(AllViews, CameraIsARotation) {
  const Matrix3 R = Camera::for_view(GetParam()).R_SB();
  EXPECT_LT((R * R.transpose() - Matrix3::Identity()).norm(), tol::kRotation);
  EXPECT_NEAR(R.determinant(), 1.0, tol::kRotation);
}

TEST_P(AllViews, ProjectionDiscardsOnlyTheViewingAxis) {
  // Orthographic: moving a point along the viewing axis changes its depth, not its projection.
  const Camera cam = Camera::for_view(GetParam());
  const Vector3 p(0.3, -1.2, 0.7);
  const Vector3 q = p + 2.5 * cam.toward_viewer();
  EXPECT_LT((cam.project(p) - cam.project(q)).norm(), kTight);
  EXPECT_NEAR(cam.depth(q) - cam.depth(p), 2.5, kTight);
}

INSTANTIATE_TEST_SUITE_P(Views, AllViews, ::testing::Values(View::kIso, View::kTop, View::kFront));

TEST(Camera, FrontViewPutsPlusZAtTheTopAndPlusXRight) {
  const Camera cam = Camera::for_view(View::kFront);
  EXPECT_NEAR(cam.project(Vector3::UnitZ()).y(), 1.0, kTight);
  EXPECT_NEAR(cam.project(Vector3::UnitZ()).x(), 0.0, kTight);
  EXPECT_NEAR(cam.project(Vector3::UnitX()).x(), 1.0, kTight);
  // The viewer stands on −y: a point at −y is nearer.
  EXPECT_GT(cam.depth(-Vector3::UnitY()), cam.depth(Vector3::Zero()));
  EXPECT_LT((cam.toward_viewer() + Vector3::UnitY()).norm(), kTight);
}

TEST(Camera, TopViewLooksDownMinusZ) {
  const Camera cam = Camera::for_view(View::kTop);
  EXPECT_LT((cam.toward_viewer() - Vector3::UnitZ()).norm(), kTight);  // viewer above, looking along −z
  EXPECT_GT(cam.depth(Vector3(0, 0, 1)), cam.depth(Vector3(0, 0, -1)));
  EXPECT_NEAR(cam.project(Vector3::UnitX()).x(), 1.0, kTight);  // plan view: +x right
  EXPECT_NEAR(cam.project(Vector3::UnitY()).y(), 1.0, kTight);  // +y up
  EXPECT_LT(cam.project(Vector3::UnitZ()).norm(), kTight);      // z is the viewing axis
}

TEST(Camera, IsoViewerAtDocumentedAzimuthAndElevation) {
  const Camera cam = Camera::for_view(View::kIso);
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double az = kIsoAzimuthDeg * kDeg, el = kIsoElevationDeg * kDeg;
  const Vector3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  EXPECT_LT((cam.toward_viewer() - d).norm(), kTight);
  // Vertical lines stay vertical and point up on screen; horizontal lines have no depth tilt of the up axis.
  EXPECT_NEAR(cam.project(Vector3::UnitZ()).x(), 0.0, kTight);
  EXPECT_NEAR(cam.project(Vector3::UnitZ()).y(), std::cos(el), kTight);
  // All three axes are visible (none is end-on).
  for (int k = 0; k < 3; ++k) EXPECT_GT(cam.project(Vector3::Unit(k)).norm(), 0.3) << "axis " << k;
}

TEST(Camera, AzimuthElevationMatchesNamedViews) {
  EXPECT_LT((Camera::from_azimuth_elevation(-90.0, 0.0).R_SB() - Camera::for_view(View::kFront).R_SB()).norm(),
            kTight);
  EXPECT_LT((Camera::from_azimuth_elevation(-90.0, 90.0).R_SB() - Camera::for_view(View::kTop).R_SB()).norm(),
            kTight);
}

TEST(Camera, ViewNamesRoundTrip) {
  for (View v : {View::kIso, View::kTop, View::kFront}) EXPECT_EQ(parse_view(view_name(v)), v);
}

TEST(Camera, UnknownViewNameIsAnInputError) {
  try {
    (void)parse_view("side");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "view: unknown view 'side' (expected iso, top or front)");
  }
}

}  // namespace
}  // namespace dodeca::render
