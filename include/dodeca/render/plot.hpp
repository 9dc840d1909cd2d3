#pragma once
/// @file A small plotting layer on the painter: a figure in pixel coordinates, plot areas with a
/// linear or log-10 axis, axes with ticks, grid and labels, data series and legends. The plots of
/// the allocation sweep, the flight plots and the deformed frames are drawn with it.
///
/// Figure coordinates are pixels with y down, as pictures are laid out; the figure records on a
/// Painter whose screen units are those pixels with y up (Viewport scale 1, origin at the bottom).

#include <optional>
#include <string>
#include <vector>

#include "dodeca/render/painter.hpp"

namespace dodeca::render {

/// A picture of `width_px` × `height_px` recorded on a painter; written as SVG or PNG.
class Figure {
 public:
  Figure(int width_px, int height_px);
  [[nodiscard]] int width() const noexcept { return width_; }
  [[nodiscard]] int height() const noexcept { return height_; }
  /// Pixel (x right, y down) to the painter's screen units.
  [[nodiscard]] Vector2 at(double x_px, double y_px) const { return {x_px, height_ - y_px}; }
  void line(double x0, double y0, double x1, double y1, const Stroke& stroke, double depth = 0.0);
  /// Consecutive segments through `points` (pixels).
  void polyline(const std::vector<Vector2>& points, const Stroke& stroke, double depth = 0.0);
  /// Closed polygon through `points` (pixels).
  void polygon(const std::vector<Vector2>& points, std::optional<Rgba> fill, std::optional<Stroke> stroke,
               double depth = 0.0);
  void rect(double x, double y, double w, double h, std::optional<Rgba> fill, std::optional<Stroke> stroke,
            double depth = 0.0);
  void text(double x, double y, std::string text, const TextStyle& style, double depth = 0.0);
  /// Shaft from `from` to `to` (pixels) and a filled head of length `head_px`.
  void arrow(const Vector2& from, const Vector2& to, const Stroke& stroke, double head_px, double depth = 0.0);
  [[nodiscard]] const Painter& painter() const noexcept { return painter_; }
  /// Writes the figure on a white background to `path` (".svg" or ".png").
  /// @throws InputError for another extension, a size outside write_image's range or a file that
  /// cannot be written.
  void write(const std::string& path) const;

 private:
  int width_, height_;
  Painter painter_;
};

/// One axis of a plot area: the data range and its scale.
struct Axis {
  double lo = 0.0, hi = 1.0;
  bool log10 = false;  ///< logarithmic (lo, hi > 0)
};

/// A rectangle of the figure (pixels, y down) onto which data coordinates are mapped.
struct PlotArea {
  double left = 0.0, top = 0.0, width = 1.0, height = 1.0;
  Axis x, y;
  /// Pixel abscissa of data x / ordinate of data y.
  [[nodiscard]] double px(double x) const;
  [[nodiscard]] double py(double y) const;
};

/// How draw_axes draws a plot area's frame.
struct AxesStyle {
  std::string xlabel, ylabel;
  int x_ticks = 8, y_ticks = 5;  ///< target numbers of ticks on linear axes
  bool grid = true;              ///< grid lines at the ticks
  bool x_tick_labels = true;
  double font_px = 12.0;
  double ylabel_offset_px = 52.0;  ///< distance of the (vertical) y label from the frame
};

/// A "nice" tick step (1, 2 or 5 × 10^k) for `span` and a target number of ticks.
[[nodiscard]] double nice_step(double span, int ticks);

/// A tick label with as many decimals as `step` needs; round-off around 0 prints as 0.
[[nodiscard]] std::string tick_label(double value, double step);

/// White background, grid, ticks with labels (a log axis gets one tick per decade), the frame
/// and the axis labels of `area`.
void draw_axes(Figure& fig, const PlotArea& area, const AxesStyle& style);

/// The polyline of (x_i, y_i) in `area`; y is clamped to the area's range and a non-finite y
/// breaks the line.
void draw_series(Figure& fig, const PlotArea& area, const std::vector<double>& x, const std::vector<double>& y,
                 const Stroke& stroke);

/// The horizontal line at data y across `area`.
void draw_hline(Figure& fig, const PlotArea& area, double y, const Stroke& stroke);

/// A legend entry: a swatch of `stroke` and a label.
struct LegendEntry {
  std::string label;
  Stroke stroke;
  double swatch_px = 18.0;
};

/// The entries one per row from (x, y) (pixels, the first row's centre line).
void draw_legend(Figure& fig, double x, double y, const std::vector<LegendEntry>& entries, double row_px = 16.0,
                 double font_px = 12.0);

/// A qualitative palette of 10 distinct hues, cycled.
[[nodiscard]] Rgba palette(int i);

}  // namespace dodeca::render
