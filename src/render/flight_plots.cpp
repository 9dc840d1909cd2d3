#include "dodeca/render/flight_plots.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "dodeca/status.hpp"
#include "dodeca/render/plot.hpp"

namespace dodeca::render {
namespace {

using sim::SimResult;
using sim::SimSample;

/// Shortest time axis drawn (s), for single-sample results.
constexpr double kMinTimeSpan = 1e-3;
/// Layout (pixels): margins around the two panels and the gap between them.
constexpr double kLeft = 80, kRight = 150, kTop = 40, kGap = 50, kBottom = 50;
/// Most rotors listed in the legend.
constexpr int kMaxLegendRotors = 16;

/// Pads [lo, hi] to at least `min_span`, then by 15 %.
void pad(double& lo, double& hi, double min_span) {
  const double mid = 0.5 * (lo + hi);
  const double span = std::max(hi - lo, min_span) * 1.15;
  lo = mid - 0.5 * span;
  hi = mid + 0.5 * span;
}

/// Time series of one quantity of the samples.
template <class F>
std::vector<double> column(const std::vector<SimSample>& s, F value) {
  std::vector<double> v;
  v.reserve(s.size());
  for (const SimSample& sm : s) v.push_back(value(sm));
  return v;
}

void draw(Figure& fig, const SimResult& r, const FlightPlotOptions& opt) {
  const double W = opt.width_px, H = opt.height_px;
  const auto& s = r.samples;
  const double t0 = s.front().t, t1 = std::max(s.back().t, t0 + kMinTimeSpan);
  const int n = static_cast<int>(s.front().u.size());
  double umin = std::numeric_limits<double>::infinity(), umax = -umin, amin = umin, amax = -umin;
  for (const SimSample& sm : s) {
    umin = std::min(umin, sm.u.minCoeff());
    umax = std::max(umax, sm.u.maxCoeff());
    amin = std::min({amin, sm.rpy_deg.minCoeff(), sm.yaw_ref_deg});
    amax = std::max({amax, sm.rpy_deg.maxCoeff(), sm.yaw_ref_deg});
  }
  pad(umin, umax, 0.05);
  umin = std::max(umin, 0.0);
  pad(amin, amax, 1.0);
  const double ph = (H - kTop - kGap - kBottom) / 2.0, pw = W - kLeft - kRight;
  const PlotArea pu{kLeft, kTop, pw, ph, {t0, t1}, {umin, umax}};
  const PlotArea pa{kLeft, kTop + ph + kGap, pw, ph, {t0, t1}, {amin, amax}};
  std::string title = opt.title.empty() ? std::string(to_string(r.scenario)) : opt.title;
  if (r.wake_enabled) title += " (rotor-wake model on)";
  TextStyle ts;
  ts.size_px = 15;
  fig.text(kLeft + 0.5 * pw, 20, title, ts);
  AxesStyle top;
  top.ylabel = "Motor input";
  top.x_tick_labels = false;
  draw_axes(fig, pu, top);
  const std::vector<double> t = column(s, [](const SimSample& sm) { return sm.t; });
  std::vector<LegendEntry> rotors;
  for (int i = 0; i < n; ++i) {
    const Stroke st{palette(i), 1.2, 0.0};
    draw_series(fig, pu, t, column(s, [i](const SimSample& sm) { return sm.u(i); }), st);
    if (i >= kMaxLegendRotors) continue;
    std::string name(1, 'u');  // (not "u" + ...: g++ 12 reports a false -Wrestrict there)
    name += std::to_string(i);
    rotors.push_back({name, Stroke{st.color, 3.0, 0.0}});
  }
  AxesStyle bottom;
  bottom.ylabel = "Attitude (deg)";
  bottom.xlabel = "Time (s)";
  draw_axes(fig, pa, bottom);
  const char* names[3] = {"Roll", "Pitch", "Yaw"};
  const Rgba att[3] = {palette(3), palette(2), palette(0)};
  std::vector<LegendEntry> angles;
  for (int k = 0; k < 3; ++k) {
    draw_series(fig, pa, t, column(s, [k](const SimSample& sm) { return sm.rpy_deg(k); }), Stroke{att[k], 1.5, 0.0});
    angles.push_back({names[k], Stroke{att[k], 3.0, 0.0}});
  }
  const Stroke ref{att[2], 1.0, 5.0};
  draw_series(fig, pa, t, column(s, [](const SimSample& sm) { return sm.yaw_ref_deg; }), ref);
  angles.push_back({"Yaw ref.", ref});
  draw_legend(fig, kLeft + pw + 15, kTop + 6, rotors);
  draw_legend(fig, kLeft + pw + 15, kTop + ph + kGap + 6, angles);
}

}  // namespace

void write_flight_plot(const SimResult& result, const std::string& path, const FlightPlotOptions& opt) {
  if (result.samples.empty()) throw InputError("plot: the simulation recorded no samples");
  if (opt.width_px < 200 || opt.height_px < 200) throw InputError("plot: width_px and height_px must be >= 200");
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".svg") throw InputError("--plot: file name must end in .png or .svg, got '" + path + "'");
  Figure fig(opt.width_px, opt.height_px);
  draw(fig, result, opt);
  try {
    fig.write(path);
  } catch (const InputError&) {
    throw InputError("--plot: cannot write '" + path + "'");
  }
}

}  // namespace dodeca::render
