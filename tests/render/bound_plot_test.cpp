// The certification plot: the bound above the incumbent where both are known, the gap between
// them shaded, nothing drawn where a value is not known yet, and its bad input named.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "dodeca/render/bound_plot.hpp"
#include "dodeca/render/plot.hpp"
#include "dodeca/status.hpp"
#include "../support/png_reader.hpp"

namespace dodeca::render {
namespace {

namespace fs = std::filesystem;
using test_support::Png;

/// Colour distance at which a pixel counts as "that colour" (8-bit quantisation, antialiasing).
constexpr double kColourTol = 0.08;
constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

bool is(const Vector3& px, const Rgba& c) { return (px - Vector3(c.r, c.g, c.b)).norm() < kColourTol; }

/// The first row of column x, from the top, with colour c; -1 if none.
int first_row(const Png& png, int x, const Rgba& c) {
  for (int y = 0; y < png.height(); ++y)
    if (is(png.rgb(x, y), c)) return y;
  return -1;
}

TEST(BoundPlot, TheBoundLiesAboveTheIncumbentWithTheGapShaded) {
  // No incumbent for the first 2 s; then the bound falls 8 → 5 and the incumbent rises 2 → 5.
  const std::vector<BoundPoint> h{{0.0, kUnknown, 10.0}, {2.0, 2.0, 8.0}, {5.0, 5.0, 5.0}};
  const fs::path out = fs::temp_directory_path() / ("dodeca_bound_plot_" + std::to_string(::getpid()) + ".png");
  BoundPlotOptions o;
  write_bound_plot(h, out.string(), o);
  const Png png(out.string());
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), o.width_px);
  EXPECT_EQ(png.height(), o.height_px);
  // The plot area spans 80 … width − 150 px for 0 … 5 s.
  auto column = [&](double t) { return static_cast<int>(std::lround(80.0 + t / 5.0 * (o.width_px - 230.0))); };
  const Rgba bound = palette(3), incumbent = palette(0);
  const int early = column(1.0), late = column(3.5);
  EXPECT_GE(first_row(png, early, bound), 0);
  EXPECT_EQ(first_row(png, early, incumbent), -1);  // not known yet: not drawn
  const int b = first_row(png, late, bound), i = first_row(png, late, incumbent);
  ASSERT_GE(b, 0);
  ASSERT_GE(i, 0);
  EXPECT_LT(b, i);  // pixel rows grow downwards: the bound is above
  // Between them, the shaded band: the bound's colour faint over white.
  const Vector3 mid = png.rgb(late, (b + i) / 2);
  EXPECT_LT(mid.minCoeff(), 0.99);
  EXPECT_GT(mid.minCoeff(), 0.7);
  fs::remove(out);
}

TEST(BoundPlot, BadInputIsNamed) {
  const std::string png = (fs::temp_directory_path() / "dodeca_bound_plot_bad.png").string();
  auto message = [&](const std::vector<BoundPoint>& h, const std::string& path) {
    try {
      write_bound_plot(h, path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({}, png).find("empty"), std::string::npos);
  EXPECT_NE(message({{2.0, 1.0, 3.0}, {1.0, 1.0, 2.0}}, png).find("point 1 goes back in time"), std::string::npos);
  EXPECT_NE(message({{0.0, 1.0, 3.0}}, "/tmp/x.bmp").find(".png or .svg"), std::string::npos);
  EXPECT_NE(message({{0.0, 1.0, 3.0}}, "/nonexistent-dir/x.png").find("cannot write"), std::string::npos);
}

}  // namespace
}  // namespace dodeca::render
