// Drawings of Figs. 8-10 from the allocation sweep, on the plotting layer.
#include "dodeca/render/sweep_plots.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "dodeca/render/plot.hpp"
#include "dodeca/status.hpp"

namespace dodeca::render {

using allocation::Hull;
using allocation::ReachableProjection;

namespace {

/// Line-plot size and margins (pixels); the legend sits in the right margin.
constexpr int kPlotW = 760, kPlotH = 480;
constexpr double kMarginL = 70, kMarginR = 150, kMarginT = 40, kMarginB = 50;
/// Power curves sit in a narrow band: the y axis zooms on it when every value is above this
/// fraction of the largest.
constexpr double kZoomFraction = 0.5;
/// Keeps a zoomed band of a single value non-empty (relative to the value).
constexpr double kMinBandFraction = 1e-12;
/// Depth of what is drawn behind every facet (the axes of a reachable set).
constexpr double kBehind = -std::numeric_limits<double>::max();
/// Reachable-set grid: cell size, title band and label column (pixels); the view (orthographic).
constexpr double kCell = 300, kGridTop = 40, kGridLeft = 110;
constexpr double kAzimuthDeg = 35, kElevationDeg = 25;
/// A hull fills this fraction of its cell (its circumscribed radius √3 · extent).
constexpr double kHullFill = 0.42;

/// Writes `<base>.svg` and `<base>.png`.
void emit(const std::filesystem::path& base, const Figure& fig) {
  try {
    fig.write(base.string() + ".svg");
    fig.write(base.string() + ".png");
  } catch (const InputError&) {
    throw InputError("cannot write picture '" + base.string() + ".{svg,png}'");
  }
}

TextStyle text_style(double size, TextAnchor anchor = TextAnchor::kCenter) {
  TextStyle t;
  t.size_px = size;
  t.anchor = anchor;
  return t;
}

/// The y range of a line plot: from 0, or zoomed on a band far from 0, with 5 % headroom.
Axis y_range(const std::vector<Series>& series, const std::vector<HLine>& hlines) {
  double ymax = -std::numeric_limits<double>::infinity(), ylo = std::numeric_limits<double>::infinity();
  for (const auto& s : series)
    for (double y : s.y)
      if (std::isfinite(y)) {
        ymax = std::max(ymax, y);
        ylo = std::min(ylo, y);
      }
  for (const auto& h : hlines) {
    ymax = std::max(ymax, h.y);
    ylo = std::min(ylo, h.y);
  }
  Axis a{0.0, ymax};
  if (ylo > kZoomFraction * ymax) a.lo = ylo - 0.1 * (ymax - ylo + kMinBandFraction * ymax);
  if (!(a.hi > a.lo)) a.hi = a.lo + 1.0;
  a.hi += 0.05 * (a.hi - a.lo);
  return a;
}

}  // namespace

void line_plot(const std::filesystem::path& base, const std::string& title, const std::string& xlabel,
               const std::string& ylabel, const std::vector<Series>& series, const std::vector<HLine>& hlines) {
  Axis x{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), true};
  for (const auto& s : series)
    for (double v : s.x) {
      x.lo = std::min(x.lo, v);
      x.hi = std::max(x.hi, v);
    }
  if (!(x.lo > 0.0 && x.hi > x.lo)) throw InputError("line_plot: x: need positive, distinct values (log axis)");
  Figure fig(kPlotW, kPlotH);
  const PlotArea area{kMarginL, kMarginT, kPlotW - kMarginL - kMarginR, kPlotH - kMarginT - kMarginB, x,
                      y_range(series, hlines)};
  fig.text(kPlotW / 2.0, 20, title, text_style(14));
  AxesStyle st;
  st.xlabel = xlabel;
  st.ylabel = ylabel;
  st.grid = false;
  st.font_px = 11;
  draw_axes(fig, area, st);
  std::vector<LegendEntry> legend;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Stroke pen{palette(static_cast<int>(i)), 2.0, 0.0};
    draw_series(fig, area, series[i].x, series[i].y, pen);
    legend.push_back({series[i].name, pen, 25.0});
  }
  for (const auto& h : hlines) {
    const Stroke pen{Rgba{0.2, 0.2, 0.2}, 1.5, h.dash == 1 ? 6.0 : 2.0};
    draw_hline(fig, area, h.y, pen);
    legend.push_back({h.name, pen, 25.0});
  }
  draw_legend(fig, kPlotW - kMarginR + 10, kMarginT + 15, legend, 18.0, 11.0);
  emit(base, fig);
}

namespace {

/// Orthographic view of the reachable sets: screen axes and the direction towards the viewer.
struct HullView {
  Eigen::Vector3d right, up, towards, light;
  HullView() {
    constexpr double deg = std::numbers::pi / 180.0;
    const double az = kAzimuthDeg * deg, el = kElevationDeg * deg;
    right = Eigen::Vector3d(std::cos(az), std::sin(az), 0);
    towards = Eigen::Vector3d(-std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el));
    up = -towards.cross(right).normalized();
    light = (towards + Eigen::Vector3d(0.3, -0.2, 0.6)).normalized();
  }
};

/// One hull (its points P, facets of H) in the cell centred at (cx, cy), with its three axes.
void draw_hull(Figure& fig, const HullView& v, const Eigen::MatrixXd& P, const Hull& H, double extent, double cx,
               double cy, const std::array<const char*, 3>& labels) {
  const double sc = kHullFill * kCell / (std::sqrt(3.0) * extent);
  auto proj = [&](const Eigen::Vector3d& p) { return Vector2(cx + sc * p.dot(v.right), cy - sc * p.dot(v.up)); };
  const Stroke axis{Rgba{0.4, 0.4, 0.4}, 0.8, 0.0};
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e(a) = extent * 1.1;
    const Vector2 q = proj(e);
    fig.polyline({proj(Eigen::Vector3d::Zero()), q}, axis, kBehind);
    fig.text(q.x() + 2, q.y(), labels[static_cast<std::size_t>(a)], text_style(10, TextAnchor::kLeft), kBehind);
  }
  // Facets at their mean depth (the painter paints back to front), Lambert shading.
  const Stroke edge{Rgba{0.1, 0.1, 0.2, 0.3}, 0.3, 0.0};
  for (std::size_t f = 0; f < H.facet_vertices.size(); ++f) {
    double depth = 0;
    std::vector<Vector2> pts;
    for (int i : H.facet_vertices[f]) {
      depth += P.col(i).dot(v.towards);
      pts.push_back(proj(P.col(i)));
    }
    const double shade = 0.35 + 0.6 * std::max(0.0, H.normals.col(static_cast<Eigen::Index>(f)).dot(v.light));
    fig.polygon(pts, Rgba{0.25 * shade, 0.45 * shade, 0.9 * shade, 0.85}, edge,
                depth / static_cast<double>(H.facet_vertices[f].size()));
  }
}

}  // namespace

void polytope_grid(const std::filesystem::path& base, const std::string& title,
                   const std::vector<ReachableProjection>& sets) {
  const double w = kGridLeft + 2 * kCell, h = kGridTop + kCell * static_cast<double>(std::max<std::size_t>(1, sets.size()));
  std::array<double, 2> extent{0, 0};
  for (const auto& s : sets) {
    if (!s.valid) continue;
    extent[0] = std::max(extent[0], s.thrust_points.cwiseAbs().maxCoeff());
    extent[1] = std::max(extent[1], s.torque_points.cwiseAbs().maxCoeff());
  }
  Figure fig(static_cast<int>(w), static_cast<int>(h));
  fig.text(w / 2, 20, title, text_style(13));
  const HullView view;
  for (std::size_t row = 0; row < sets.size(); ++row) {
    const auto& s = sets[row];
    const double cy = kGridTop + kCell * (static_cast<double>(row) + 0.5);
    fig.text(8, cy, s.label, text_style(12, TextAnchor::kLeft));
    if (!s.valid) continue;
    // The cells do not overlap, so the painter's global depth order only matters within one.
    draw_hull(fig, view, s.thrust_points, s.thrust_hull, extent[0], kGridLeft + 0.5 * kCell, cy, {"fx", "fy", "fz"});
    draw_hull(fig, view, s.torque_points, s.torque_hull, extent[1], kGridLeft + 1.5 * kCell, cy, {"tx", "ty", "tz"});
  }
  emit(base, fig);
}

void write_sweep_pictures(const allocation::SweepData& d, const std::filesystem::path& dir, const std::string& title) {
  const auto& names = allocation::subspace_names();
  // Pictures.
  std::vector<Series> fig8;
  for (int k = 0; k < allocation::kNumSubspaces; ++k) {
    Series sr;
    sr.name = names[static_cast<std::size_t>(k)];
    for (const auto& pt : d.points) {
      sr.x.push_back(pt.s);
      sr.y.push_back(pt.authority.radius[static_cast<std::size_t>(k)]);
    }
    fig8.push_back(sr);
  }
  line_plot(dir / "fig8_authority", title + ": authority of C_s (Fig. 8)", "s", "ball radius (N, N m)", fig8, {});
  Series p9;
  p9.name = "C_s";
  for (const auto& pt : d.points) {
    p9.x.push_back(pt.s);
    p9.y.push_back(pt.max_avg_power);
  }
  line_plot(dir / "fig9_power", title + ": max average module power (Fig. 9)", "s", "E|u|^1.5 (units of P at u=1)",
                    {p9}, {{"Program III.4", d.power_optimal_power, 1}, {"pinv", d.pinv_power, 2}});
  polytope_grid(dir / "fig10_reachable", title + ": reachable thrusts (N) and torques (N m) (Fig. 10)", d.sets);
}

}  // namespace dodeca::render
