// The plotting layer: figures in pixels on the painter, axes, series and legends.
#include "dodeca/render/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dodeca/render/cairo_backend.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::render {

namespace {
/// Relative slack so the last tick of an axis is drawn despite round-off in the loop.
constexpr double kTickSlack = 1e-9;
/// Tick marks outside the frame (pixels) and the gap to their labels.
constexpr double kTickLength = 5.0;
constexpr double kTickLabelGap = 8.0;
/// Consecutive segments of a dashed polyline turning by less than this (sine of the angle) are
/// drawn as one.
constexpr double kCollinearSine = 1e-9;
/// Grid and frame pens.
const Stroke kGridStroke{Rgba{0.88, 0.88, 0.88}, 0.5, 0.0};
const Stroke kFrameStroke{Rgba{0.0, 0.0, 0.0}, 1.0, 0.0};

TextStyle style(double size, TextAnchor anchor, double angle = 0.0) {
  TextStyle t;
  t.size_px = size;
  t.anchor = anchor;
  t.angle_deg = angle;
  return t;
}
}  // namespace

Figure::Figure(int width_px, int height_px) : width_(width_px), height_(height_px) {}

void Figure::line(double x0, double y0, double x1, double y1, const Stroke& stroke, double depth) {
  painter_.line(depth, at(x0, y0), at(x1, y1), stroke);
}

void Figure::polyline(const std::vector<Vector2>& points, const Stroke& stroke, double depth) {
  // A dashed line is drawn segment by segment and each segment restarts its dash pattern: points
  // on a straight run are dropped so that the dashes run on across them.
  std::vector<Vector2> pts;
  for (const Vector2& p : points) {
    if (stroke.dash_px > 0.0 && pts.size() >= 2) {
      const Vector2 a = pts.back() - pts[pts.size() - 2], b = p - pts.back();
      const double cross = a.x() * b.y() - a.y() * b.x();
      if (a.dot(b) > 0.0 && std::abs(cross) <= kCollinearSine * a.norm() * b.norm()) pts.pop_back();
    }
    pts.push_back(p);
  }
  for (std::size_t i = 1; i < pts.size(); ++i)
    painter_.line(depth, at(pts[i - 1].x(), pts[i - 1].y()), at(pts[i].x(), pts[i].y()), stroke);
}

void Figure::polygon(const std::vector<Vector2>& points, std::optional<Rgba> fill, std::optional<Stroke> stroke,
                     double depth) {
  std::vector<Vector2> s;
  s.reserve(points.size());
  for (const auto& p : points) s.push_back(at(p.x(), p.y()));
  painter_.polygon(depth, std::move(s), fill, stroke);
}

void Figure::rect(double x, double y, double w, double h, std::optional<Rgba> fill, std::optional<Stroke> stroke,
                  double depth) {
  polygon({{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}, fill, stroke, depth);
}

void Figure::text(double x, double y, std::string text, const TextStyle& style, double depth) {
  painter_.text(depth, at(x, y), std::move(text), style);
}

void Figure::arrow(const Vector2& from, const Vector2& to, const Stroke& stroke, double head_px, double depth) {
  painter_.arrow(depth, at(from.x(), from.y()), at(to.x(), to.y()), stroke, head_px);
}

void Figure::write(const std::string& path) const {
  Viewport vp;
  vp.origin_px = Vector2(0.0, height_);
  write_image(path, width_, height_, Rgba{1.0, 1.0, 1.0}, [&](Canvas& c) { painter_.paint(c, vp); });
}

double PlotArea::px(double v) const {
  const double t = x.log10 ? (std::log10(v) - std::log10(x.lo)) / (std::log10(x.hi) - std::log10(x.lo))
                           : (v - x.lo) / (x.hi - x.lo);
  return left + t * width;
}

double PlotArea::py(double v) const {
  const double t = y.log10 ? (std::log10(v) - std::log10(y.lo)) / (std::log10(y.hi) - std::log10(y.lo))
                           : (v - y.lo) / (y.hi - y.lo);
  return top + height - t * height;
}

double nice_step(double span, int ticks) {
  const double raw = span / std::max(ticks, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

std::string tick_label(double value, double step) {
  char buf[32];
  const int digits = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - kTickSlack));
  std::snprintf(buf, sizeof buf, "%.*f", digits, std::abs(value) < tol::kPrintZero ? 0.0 : value);
  return buf;
}

namespace {

/// Tick positions of an axis: every decade of a log axis, multiples of a nice step otherwise.
std::vector<std::pair<double, std::string>> ticks(const Axis& a, int target) {
  std::vector<std::pair<double, std::string>> out;
  if (a.log10) {
    const double l0 = std::log10(a.lo), l1 = std::log10(a.hi);
    for (int e = static_cast<int>(std::ceil(l0 - kTickSlack)); e <= static_cast<int>(std::floor(l1 + kTickSlack)); ++e) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", std::pow(10.0, e));
      out.push_back({std::pow(10.0, e), buf});
    }
    return out;
  }
  const double step = nice_step(a.hi - a.lo, target);
  for (double v = std::ceil(a.lo / step) * step; v <= a.hi + kTickSlack * step; v += step)
    out.push_back({v, tick_label(v, step)});
  return out;
}

}  // namespace

void draw_axes(Figure& fig, const PlotArea& a, const AxesStyle& st) {
  const double bottom = a.top + a.height, right = a.left + a.width;
  fig.rect(a.left, a.top, a.width, a.height, Rgba{1.0, 1.0, 1.0}, std::nullopt);
  for (const auto& [v, label] : ticks(a.x, st.x_ticks)) {
    const double x = a.px(v);
    if (st.grid) fig.line(x, a.top, x, bottom, kGridStroke);
    fig.line(x, bottom, x, bottom + kTickLength, kFrameStroke);
    if (st.x_tick_labels) fig.text(x, bottom + kTickLength + kTickLabelGap, label, style(st.font_px, TextAnchor::kCenter));
  }
  for (const auto& [v, label] : ticks(a.y, st.y_ticks)) {
    const double y = a.py(v);
    if (st.grid) fig.line(a.left, y, right, y, kGridStroke);
    fig.line(a.left - kTickLength, y, a.left, y, kFrameStroke);
    fig.text(a.left - kTickLength - 3.0, y, label, style(st.font_px, TextAnchor::kRight));
  }
  fig.rect(a.left, a.top, a.width, a.height, std::nullopt, kFrameStroke);
  if (!st.xlabel.empty())
    fig.text(a.left + 0.5 * a.width, bottom + kTickLength + 2.5 * kTickLabelGap + st.font_px, st.xlabel,
             style(st.font_px, TextAnchor::kCenter));
  if (!st.ylabel.empty())
    fig.text(a.left - st.ylabel_offset_px, a.top + 0.5 * a.height, st.ylabel, style(st.font_px, TextAnchor::kCenter, 90.0));
}

void draw_series(Figure& fig, const PlotArea& a, const std::vector<double>& x, const std::vector<double>& y,
                 const Stroke& stroke) {
  const double lo = std::min(a.y.lo, a.y.hi), hi = std::max(a.y.lo, a.y.hi);
  std::vector<Vector2> run;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!std::isfinite(y[i])) {
      fig.polyline(run, stroke);
      run.clear();
      continue;
    }
    run.emplace_back(a.px(x[i]), a.py(std::clamp(y[i], lo, hi)));
  }
  fig.polyline(run, stroke);
}

void draw_hline(Figure& fig, const PlotArea& a, double y, const Stroke& stroke) {
  fig.line(a.left, a.py(y), a.left + a.width, a.py(y), stroke);
}

void draw_legend(Figure& fig, double x, double y, const std::vector<LegendEntry>& entries, double row_px,
                 double font_px) {
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double yi = y + row_px * static_cast<double>(i);
    fig.line(x, yi, x + entries[i].swatch_px, yi, entries[i].stroke);
    fig.text(x + 24.0, yi, entries[i].label, style(font_px, TextAnchor::kLeft));
  }
}

Rgba palette(int i) {
  static const Rgba kColours[] = {{0.12, 0.47, 0.71}, {1.00, 0.50, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                                  {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50},
                                  {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};
  constexpr int kCount = static_cast<int>(sizeof(kColours) / sizeof(kColours[0]));
  return kColours[((i % kCount) + kCount) % kCount];
}

}  // namespace dodeca::render
