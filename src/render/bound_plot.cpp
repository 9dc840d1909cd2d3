#include "dodeca/render/bound_plot.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "dodeca/render/plot.hpp"
#include "dodeca/status.hpp"

namespace dodeca::render {
namespace {

/// Layout (pixels) around the plot area.
constexpr double kLeft = 80, kRight = 150, kTop = 40, kBottom = 50;
/// Shortest time axis drawn (s): a proof within its first progress interval has one point.
constexpr double kMinTimeSpan = 1.0;

/// Step curve of a value held until the next point, to `t_end`.
void steps(const std::vector<BoundPoint>& h, double (*value)(const BoundPoint&), double t_end,
           std::vector<double>& x, std::vector<double>& y) {
  for (std::size_t k = 0; k < h.size(); ++k) {
    const double next = k + 1 < h.size() ? h[k + 1].seconds : t_end;
    x.push_back(h[k].seconds);
    y.push_back(value(h[k]));
    x.push_back(next);
    y.push_back(value(h[k]));
  }
}

void draw(Figure& fig, const std::vector<BoundPoint>& h, const BoundPlotOptions& opt) {
  const double W = opt.width_px, H = opt.height_px;
  const double t0 = 0.0, t1 = std::max(h.back().seconds, h.front().seconds + kMinTimeSpan);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& p : h)
    for (double v : {p.incumbent, p.bound})
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
  lo = std::min(lo, 0.0);
  hi = hi + 0.08 * std::max(hi - lo, 1e-9);
  const PlotArea area{kLeft, kTop, W - kLeft - kRight, H - kTop - kBottom, {t0, t1}, {lo, hi}};
  TextStyle ts;
  ts.size_px = 15;
  fig.text(kLeft + 0.5 * area.width, 20, opt.title.empty() ? std::string("Certification: bound and incumbent") : opt.title, ts);
  AxesStyle axes;
  axes.xlabel = "Time (s)";
  axes.ylabel = opt.value_label;
  draw_axes(fig, area, axes);
  std::vector<double> tb, vb, ti, vi;
  steps(h, [](const BoundPoint& p) { return p.bound; }, t1, tb, vb);
  steps(h, [](const BoundPoint& p) { return p.incumbent; }, t1, ti, vi);
  // The gap: the band between the two steps wherever both are known.
  std::vector<Vector2> band;
  for (std::size_t k = 0; k < tb.size(); ++k)
    if (std::isfinite(vb[k]) && std::isfinite(vi[k])) band.emplace_back(area.px(tb[k]), area.py(std::min(vb[k], hi)));
  for (std::size_t k = tb.size(); k-- > 0;)
    if (std::isfinite(vb[k]) && std::isfinite(vi[k])) band.emplace_back(area.px(ti[k]), area.py(vi[k]));
  const Stroke bound{palette(3), 2.0, 0.0}, incumbent{palette(0), 2.0, 0.0};
  if (band.size() >= 3) fig.polygon(band, bound.color.with_alpha(0.12), std::nullopt);
  draw_series(fig, area, tb, vb, bound);
  draw_series(fig, area, ti, vi, incumbent);
  draw_legend(fig, kLeft + area.width + 15, kTop + 6,
              {{"proven bound", Stroke{bound.color, 3.0, 0.0}}, {"incumbent", Stroke{incumbent.color, 3.0, 0.0}}});
}

}  // namespace

void write_bound_plot(const std::vector<BoundPoint>& history, const std::string& path, const BoundPlotOptions& opt) {
  if (history.empty()) throw InputError("bound plot: the history is empty");
  for (std::size_t k = 1; k < history.size(); ++k)
    if (!(history[k].seconds >= history[k - 1].seconds))
      throw InputError("bound plot: point " + std::to_string(k) + " goes back in time");
  if (opt.width_px < 200 || opt.height_px < 200) throw InputError("bound plot: width_px and height_px must be >= 200");
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".svg") throw InputError("bound plot: file name must end in .png or .svg, got '" + path + "'");
  Figure fig(opt.width_px, opt.height_px);
  draw(fig, history, opt);
  try {
    fig.write(path);
  } catch (const InputError&) {
    throw InputError("bound plot: cannot write '" + path + "'");
  }
}

}  // namespace dodeca::render
