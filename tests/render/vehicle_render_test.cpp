// Pictures: SVG well-formed, PNG of the right size with the vehicle where the layout says it is.

#include <cairo.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "dodeca/config/builtins.hpp"
#include "dodeca/render/vehicle_render.hpp"
#include "dodeca/status.hpp"
#include "../support/png_reader.hpp"

namespace dodeca::render {
namespace {

namespace fs = std::filesystem;

fs::path scratch_dir() {
  const fs::path d = fs::temp_directory_path() / ("dodeca_render_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string run(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(::popen(cmd.c_str(), "r"), ::pclose);
  std::string out;
  std::array<char, 256> buf{};
  while (p && std::fgets(buf.data(), buf.size(), p.get())) out += buf.data();
  return out;
}

using test_support::Png;

Vector3 rgb(const Rgba& c) { return {c.r, c.g, c.b}; }
/// Colour of `c` with alpha `a` over white.
Vector3 over_white(const Rgba& c, double a) { return a * rgb(c) + (1.0 - a) * Vector3::Ones(); }

/// Colour distance at which a pixel counts as "that colour" (8-bit quantisation and antialiasing).
constexpr double kColourTol = 0.06;

TEST(RenderVehicle, SvgIsWellFormedXmlWithTheLayoutSize) {
  const fs::path out = scratch_dir() / "tetra-quad.svg";
  RenderOptions o;
  o.width_px = 640;
  const RenderResult r = render_vehicle(builtin("tetra-quad"), o, out.string());
  EXPECT_EQ(r.format, ImageFormat::kSvg);
  ASSERT_TRUE(fs::exists(out));
  const std::string got = run(
      "/usr/bin/python3 -c \"import sys, xml.etree.ElementTree as E; r = E.parse(sys.argv[1]).getroot(); "
      "print(r.tag, r.get('width'), r.get('height'), sum(1 for _ in r.iter()))\" '" +
      out.string() + "' 2>&1");
  std::istringstream in(got);
  std::string tag, w, h;
  long elements = 0;
  in >> tag >> w >> h >> elements;
  EXPECT_EQ(tag, "{http://www.w3.org/2000/svg}svg") << got;
  EXPECT_EQ(w, "640pt") << got;
  EXPECT_EQ(h, std::to_string(r.layout.height_px) + "pt") << got;
  EXPECT_GT(elements, 4 * 30) << "expected at least the 30 frame edges of each of the 4 modules";
}

TEST(RenderVehicle, PngHasTheRequestedSizeAndTheVehicleWhereTheLayoutPutsIt) {
  const Configuration c = builtin("quadrotor");
  const fs::path out = scratch_dir() / "quad-top.png";
  RenderOptions o;
  o.view = View::kTop;
  o.width_px = 700;
  const RenderResult r = render_vehicle(c, o, out.string());
  const VehicleLayout L = vehicle_layout(c, o);
  EXPECT_EQ(L.height_px, r.layout.height_px);
  Png png(out.string());
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 700);
  EXPECT_EQ(png.height(), r.layout.height_px);
  // On a ring at 0.75 r around each module centre the pixels are mostly the disc tint of its spin.
  const double rr = 0.75 * rotor_disc_radius(c);
  for (int i = 0; i < c.size(); ++i) {
    const Vector3 tint = over_white(c.spin(i) > 0 ? o.palette.cw : o.palette.ccw, o.palette.disc_alpha);
    int hits = 0;
    constexpr int kSamples = 72;
    for (int k = 0; k < kSamples; ++k) {
      const double t = 2.0 * 3.141592653589793 * k / kSamples;
      const Vector2 px = L.to_pixel(c.position(i) + rr * Vector3(std::cos(t), std::sin(t), 0.0));
      if ((png.rgb(static_cast<int>(px.x()), static_cast<int>(px.y())) - tint).norm() < kColourTol) ++hits;
    }
    EXPECT_GT(hits, kSamples / 2) << "module " << i;
  }
  // Background at the left margin, mid-height; dark title text near the top-left corner.
  EXPECT_LT((png.rgb(2, png.height() / 2) - Vector3::Ones()).norm(), kColourTol);
  int dark = 0;
  for (int y = 10; y < 45; ++y) {
    for (int x = 10; x < 200; ++x) dark += png.rgb(x, y).maxCoeff() < 0.4 ? 1 : 0;
  }
  EXPECT_GT(dark, 50) << "title text expected in the top-left corner";
}

TEST(RenderVehicle, FrontViewPutsHigherModulesHigherInTheImage) {
  const Configuration c = builtin("tetra-quad");
  RenderOptions o;
  o.view = View::kFront;
  const VehicleLayout L = vehicle_layout(c, o);
  for (int i = 0; i < c.size(); ++i) {
    for (int j = 0; j < c.size(); ++j) {
      if (c.position(i).z() > c.position(j).z() + 1e-9) {
        EXPECT_LT(L.to_pixel(c.position(i)).y(), L.to_pixel(c.position(j)).y()) << i << " above " << j;
      }
    }
  }
}

/// The overlap hatch red (#C53030, 70 % over a disc tint): red well above green and blue, which are
/// nearly equal (the orange CCW colour has green 0.3 above blue, so its hubs do not count).
bool is_overlap_red(const Vector3& p) {
  constexpr double kRedExcess = 0.25, kGreenBlueSpread = 0.12;
  return p.x() > p.y() + kRedExcess && p.x() > p.z() + kRedExcess && std::abs(p.y() - p.z()) < kGreenBlueSpread;
}

TEST(RenderVehicle, TopViewHatchesOverlapsInTheOverlapColour) {
  const Configuration c = builtin("tetra-quad");
  const fs::path out = scratch_dir() / "tetra-top.png";
  RenderOptions o;
  o.view = View::kTop;
  o.labels = false;
  const RenderResult r = render_vehicle(c, o, out.string());
  ASSERT_FALSE(r.overlaps.empty());
  Png png(out.string());
  ASSERT_TRUE(png.ok());
  // Count reddish pixels (red clearly above green and blue) inside the content area: the hatch.
  int red = 0;
  for (int y = 70; y < png.height() - 60; ++y) {
    for (int x = 0; x < png.width(); ++x) {
      const Vector3 p = png.rgb(x, y);
      red += is_overlap_red(p) ? 1 : 0;
    }
  }
  EXPECT_GT(red, 200);
  // The quadrotor's top view has none of them.
  const fs::path q = scratch_dir() / "quad-top-nolabel.png";
  (void)render_vehicle(builtin("quadrotor"), o, q.string());
  Png qp(q.string());
  int qred = 0;
  for (int y = 70; y < qp.height() - 60; ++y) {
    for (int x = 0; x < qp.width(); ++x) {
      const Vector3 p = qp.rgb(x, y);
      qred += is_overlap_red(p) ? 1 : 0;
    }
  }
  EXPECT_EQ(qred, 0);
}

TEST(RenderVehicle, BadExtensionAndWidthAreInputErrorsNamingTheField) {
  const Configuration c = builtin("quadrotor");
  try {
    (void)render_vehicle(c, RenderOptions{}, "picture.jpg");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "output file 'picture.jpg': unsupported extension '.jpg' (expected .svg or .png)");
  }
  RenderOptions o;
  o.width_px = 50;
  try {
    (void)render_vehicle(c, o, "picture.png");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "width: must be within [200, 8000] pixels, got 50");
  }
  try {
    (void)render_vehicle(c, RenderOptions{}, "/nonexistent-dir/x.png");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "output file '/nonexistent-dir/x.png': cannot be written (cairo: error while writing to output stream)");
  }
  EXPECT_EQ(image_format_for_path("A.SVG"), ImageFormat::kSvg);
  EXPECT_EQ(image_format_for_path("b.Png"), ImageFormat::kPng);
}

TEST(RenderVehicle, WidthScalesTheLayoutProportionally) {
  const Configuration c = builtin("hexarotor");
  RenderOptions small, large;
  small.width_px = 500;  // both above the width (495 px) below which pixel sizes stop shrinking
  large.width_px = 1000;
  const VehicleLayout a = vehicle_layout(c, small), b = vehicle_layout(c, large);
  EXPECT_NEAR(b.viewport.scale_px / a.viewport.scale_px, 2.0, 1e-9);
  EXPECT_NEAR(static_cast<double>(b.height_px) / a.height_px, 2.0, 0.01);
}

}  // namespace
}  // namespace dodeca::render
