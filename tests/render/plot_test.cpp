// The plotting layer on the painter: data-to-pixel maps, tick steps and labels, what the axes,
// series and legends record, and a written figure.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <variant>

#include "dodeca/render/plot.hpp"
#include "dodeca/status.hpp"

namespace dodeca::render {
namespace {

template <class P>
int count(const Figure& f) {
  int n = 0;
  for (const Primitive* p : f.painter().sorted()) n += std::holds_alternative<P>(*p);
  return n;
}

TEST(Plot, AreasMapLinearAndLogAxes) {
  const PlotArea a{10, 20, 100, 50, {0.0, 10.0}, {-1.0, 1.0}};
  EXPECT_DOUBLE_EQ(a.px(0.0), 10.0);
  EXPECT_DOUBLE_EQ(a.px(10.0), 110.0);
  EXPECT_DOUBLE_EQ(a.py(-1.0), 70.0);  // y down: the bottom of the area
  EXPECT_DOUBLE_EQ(a.py(1.0), 20.0);
  const PlotArea l{0, 0, 300, 10, {1e-2, 1e1, true}, {0.0, 1.0}};
  EXPECT_NEAR(l.px(1e-1), 100.0, 1e-12);  // one decade per 100 px
  EXPECT_NEAR(l.px(1.0), 200.0, 1e-12);
}

TEST(Plot, NiceStepsAndLabels) {
  EXPECT_DOUBLE_EQ(nice_step(10.0, 5), 2.0);
  EXPECT_DOUBLE_EQ(nice_step(1.0, 8), 0.1);
  EXPECT_DOUBLE_EQ(nice_step(37.0, 8), 5.0);
  EXPECT_NEAR(nice_step(0.003, 5), 5e-4, 1e-18);
  EXPECT_EQ(tick_label(0.25, 0.05), "0.25");
  EXPECT_EQ(tick_label(3.0, 1.0), "3");
  EXPECT_EQ(tick_label(-1e-17, 0.1), "0.0");  // round-off at 0 prints as 0, not "-0.0"
}

TEST(Plot, AxesSeriesAndLegendRecordTheirPrimitives) {
  Figure fig(400, 300);
  const PlotArea a{50, 20, 300, 200, {0.0, 10.0}, {0.0, 1.0}};
  AxesStyle st;
  st.xlabel = "time (s)";
  st.ylabel = "input";
  st.x_ticks = 5;
  draw_axes(fig, a, st);
  // Ticks 0, 2, ..., 10 (6) and 0, 0.2, ..., 1 (6): a label each, plus the two axis labels.
  EXPECT_EQ(count<TextPrim>(fig), 6 + 6 + 2);
  const int before = count<LinePrim>(fig);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  draw_series(fig, a, {0, 1, 2, 3, 4, 5}, {0.1, 0.2, nan, 0.4, 0.5, 9.0}, Stroke{palette(0), 1.0, 0.0});
  // Two runs (the NaN breaks the line): 1 + 2 segments; the last value is clamped into the area.
  EXPECT_EQ(count<LinePrim>(fig) - before, 3);
  const auto& last = std::get<LinePrim>(*fig.painter().sorted().back());
  EXPECT_NEAR(last.b.y(), fig.at(0, a.py(1.0)).y(), 1e-12);
  // A dashed series on a straight run is one segment (its dashes run on), a solid one is not merged.
  const int lines = count<LinePrim>(fig);
  draw_series(fig, a, {0, 1, 2, 3}, {0.5, 0.5, 0.5, 0.6}, Stroke{palette(0), 1.0, 4.0});
  EXPECT_EQ(count<LinePrim>(fig) - lines, 2);
  draw_series(fig, a, {0, 1, 2, 3}, {0.5, 0.5, 0.5, 0.6}, Stroke{palette(0), 1.0, 0.0});
  EXPECT_EQ(count<LinePrim>(fig) - lines, 2 + 3);
  draw_legend(fig, 360, 30, {{"a", Stroke{palette(1), 2.0, 0.0}}, {"b", Stroke{palette(2), 2.0, 4.0}}});
  EXPECT_EQ(count<TextPrim>(fig), 6 + 6 + 2 + 2);
  // The y label is vertical.
  int vertical = 0;
  for (const Primitive* p : fig.painter().sorted())
    if (const auto* t = std::get_if<TextPrim>(p)) vertical += t->style.angle_deg == 90.0;
  EXPECT_EQ(vertical, 1);
}

TEST(Plot, WritesSvgAndPngAndRejectsOtherExtensions) {
  Figure fig(200, 120);
  const PlotArea a{40, 10, 150, 90, {1.0, 100.0, true}, {0.0, 2.0}};
  draw_axes(fig, a, AxesStyle{});
  draw_series(fig, a, {1, 10, 100}, {0.5, 1.5, 1.0}, Stroke{palette(3), 2.0, 0.0});
  for (const char* ext : {".svg", ".png"}) {
    const auto path = std::filesystem::temp_directory_path() / (std::string("dodeca_plot_test") + ext);
    std::filesystem::remove(path);
    fig.write(path.string());
    EXPECT_GT(std::filesystem::file_size(path), 200u) << ext;
    std::filesystem::remove(path);
  }
  EXPECT_THROW(fig.write("/tmp/dodeca_plot_test.bmp"), InputError);
  EXPECT_EQ(palette(0).r, palette(10).r);  // the palette cycles every 10
}

}  // namespace
}  // namespace dodeca::render
