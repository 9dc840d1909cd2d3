#include "dodeca/sim/plots.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::sim {
namespace {

/// Relative slack so the last tick of an axis is drawn despite round-off in the loop.
constexpr double kTickSlack = 1e-9;
/// Shortest time axis drawn (s), for single-sample results.
constexpr double kMinTimeSpan = 1e-3;

struct Rgb {
  double r, g, b;
};

/// A qualitative palette (distinct hues) cycled over rotors.
Rgb palette(int i) {
  static const Rgb kColours[] = {{0.12, 0.47, 0.71}, {1.00, 0.50, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                                 {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50},
                                 {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};
  return kColours[static_cast<std::size_t>(i) % (sizeof(kColours) / sizeof(kColours[0]))];
}

/// "Nice" tick step (1, 2 or 5 × 10^k) for a span and a target number of ticks.
double nice_step(double span, int ticks) {
  const double raw = span / std::max(ticks, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

struct Panel {
  double x0, y0, w, h;  // device rectangle
  double t0, t1, v0, v1;
  [[nodiscard]] double px(double t) const { return x0 + (t - t0) / (t1 - t0) * w; }
  [[nodiscard]] double py(double v) const { return y0 + h - (v - v0) / (v1 - v0) * h; }
};

void text(cairo_t* cr, double x, double y, const std::string& s, double align_x = 0.0, double align_y = 0.0) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align_x * e.width - e.x_bearing, y - align_y * e.height - e.y_bearing);
  cairo_show_text(cr, s.c_str());
}

std::string num(double v, double step) {
  char buf[32];
  const int digits = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  std::snprintf(buf, sizeof buf, "%.*f", digits, std::abs(v) < tol::kPrintZero ? 0.0 : v);
  return buf;
}

void axes(cairo_t* cr, const Panel& p, const std::string& ylabel, bool xlabels) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, p.x0, p.y0, p.w, p.h);
  cairo_fill(cr);
  cairo_set_font_size(cr, 12);
  const double ts = nice_step(p.t1 - p.t0, 8), vs = nice_step(p.v1 - p.v0, 5);
  cairo_set_line_width(cr, 0.5);
  for (double t = std::ceil(p.t0 / ts) * ts; t <= p.t1 + kTickSlack * ts; t += ts) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, p.px(t), p.y0);
    cairo_line_to(cr, p.px(t), p.y0 + p.h);
    cairo_stroke(cr);
    if (xlabels) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      text(cr, p.px(t), p.y0 + p.h + 6, num(t, ts), 0.5, 0.0);
    }
  }
  for (double v = std::ceil(p.v0 / vs) * vs; v <= p.v1 + kTickSlack * vs; v += vs) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, p.x0, p.py(v));
    cairo_line_to(cr, p.x0 + p.w, p.py(v));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, p.x0 - 6, p.py(v), num(v, vs), 1.0, 0.5);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, p.x0, p.y0, p.w, p.h);
  cairo_stroke(cr);
  cairo_save(cr);
  cairo_translate(cr, p.x0 - 52, p.y0 + 0.5 * p.h);
  cairo_rotate(cr, -M_PI / 2.0);
  text(cr, 0, 0, ylabel, 0.5, 0.5);
  cairo_restore(cr);
  if (xlabels) text(cr, p.x0 + 0.5 * p.w, p.y0 + p.h + 24, "Time (s)", 0.5, 0.0);
}

template <class F>
void series(cairo_t* cr, const Panel& p, const std::vector<SimSample>& s, F value, Rgb c, double width, bool dashed) {
  cairo_set_source_rgb(cr, c.r, c.g, c.b);
  cairo_set_line_width(cr, width);
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, dashed ? 2 : 0, 0.0);
  bool first = true;
  for (const SimSample& sm : s) {
    const double v = std::clamp(value(sm), p.v0, p.v1);
    if (first) cairo_move_to(cr, p.px(sm.t), p.py(v));
    else cairo_line_to(cr, p.px(sm.t), p.py(v));
    first = false;
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, dash, 0, 0.0);
}

void draw(cairo_t* cr, const SimResult& r, const PlotOptions& opt) {
  const double W = opt.width_px, H = opt.height_px;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  const auto& s = r.samples;
  const double t0 = s.front().t, t1 = std::max(s.back().t, t0 + kMinTimeSpan);
  const int n = static_cast<int>(s.front().u.size());
  double umin = std::numeric_limits<double>::infinity(), umax = -umin, amin = umin, amax = -umin;
  for (const SimSample& sm : s) {
    umin = std::min(umin, sm.u.minCoeff());
    umax = std::max(umax, sm.u.maxCoeff());
    for (int k = 0; k < 3; ++k) {
      amin = std::min(amin, sm.rpy_deg(k));
      amax = std::max(amax, sm.rpy_deg(k));
    }
    amin = std::min(amin, sm.yaw_ref_deg);
    amax = std::max(amax, sm.yaw_ref_deg);
  }
  auto pad = [](double& lo, double& hi, double min_span) {
    const double mid = 0.5 * (lo + hi);
    const double span = std::max(hi - lo, min_span) * 1.15;
    lo = mid - 0.5 * span;
    hi = mid + 0.5 * span;
  };
  pad(umin, umax, 0.05);
  umin = std::max(umin, 0.0);
  pad(amin, amax, 1.0);
  const double left = 80, right = 150, top = 40, gap = 50, bottom = 50;
  const double ph = (H - top - gap - bottom) / 2.0, pw = W - left - right;
  const Panel pu{left, top, pw, ph, t0, t1, umin, umax};
  const Panel pa{left, top + ph + gap, pw, ph, t0, t1, amin, amax};
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 15);
  std::string title = opt.title.empty() ? std::string(to_string(r.scenario)) : opt.title;
  if (r.wake_enabled) title += " (rotor-wake model on)";
  text(cr, left + 0.5 * pw, 12, title, 0.5, 0.0);
  axes(cr, pu, "Motor input", false);
  for (int i = 0; i < n; ++i)
    series(cr, pu, s, [i](const SimSample& sm) { return sm.u(i); }, palette(i), 1.2, false);
  axes(cr, pa, "Attitude (deg)", true);
  const char* names[3] = {"Roll", "Pitch", "Yaw"};
  const Rgb att_colours[3] = {{0.84, 0.15, 0.16}, {0.17, 0.63, 0.17}, {0.12, 0.47, 0.71}};
  for (int k = 0; k < 3; ++k)
    series(cr, pa, s, [k](const SimSample& sm) { return sm.rpy_deg(k); }, att_colours[k], 1.5, false);
  series(cr, pa, s, [](const SimSample& sm) { return sm.yaw_ref_deg; }, att_colours[2], 1.0, true);
  // legends
  cairo_set_font_size(cr, 12);
  const double lx = left + pw + 15;
  const int shown = std::min(n, 16);
  for (int i = 0; i < shown; ++i) {
    const Rgb c = palette(i);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, lx, top + 4 + 16.0 * i, 18, 3);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, lx + 24, top + 5.5 + 16.0 * i, "u" + std::to_string(i), 0.0, 0.5);
  }
  for (int k = 0; k < 4; ++k) {
    const Rgb c = att_colours[std::min(k, 2)];
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    const double y = top + ph + gap + 4 + 16.0 * k;
    cairo_rectangle(cr, lx, y, k == 3 ? 8 : 18, 3);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, lx + 24, y + 1.5, k == 3 ? "Yaw ref." : names[k], 0.0, 0.5);
  }
}

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

}  // namespace

void write_flight_plot(const SimResult& result, const std::string& path, const PlotOptions& opt) {
  if (result.samples.empty()) throw InputError("plot: the simulation recorded no samples");
  if (opt.width_px < 200 || opt.height_px < 200) throw InputError("plot: width_px and height_px must be >= 200");
  cairo_surface_t* surf = nullptr;
  const bool svg = ends_with(path, ".svg");
  if (svg) {
    surf = cairo_svg_surface_create(path.c_str(), opt.width_px, opt.height_px);
  } else if (ends_with(path, ".png")) {
    surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, opt.width_px, opt.height_px);
  } else {
    throw InputError("--plot: file name must end in .png or .svg, got '" + path + "'");
  }
  if (cairo_surface_status(surf) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surf);
    throw InputError("--plot: cannot write '" + path + "'");
  }
  cairo_t* cr = cairo_create(surf);
  draw(cr, result, opt);
  cairo_destroy(cr);
  cairo_status_t st = CAIRO_STATUS_SUCCESS;
  if (svg) {
    cairo_surface_finish(surf);
    st = cairo_surface_status(surf);
  } else {
    st = cairo_surface_write_to_png(surf, path.c_str());
  }
  cairo_surface_destroy(surf);
  if (st != CAIRO_STATUS_SUCCESS) throw InputError("--plot: cannot write '" + path + "'");
}

void write_flight_csv(const SimResult& result, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw InputError("--csv: cannot write '" + path + "'");
  const int n = result.samples.empty() ? 0 : static_cast<int>(result.samples.front().u.size());
  f << "t,x,y,z,x_ref,y_ref,z_ref,roll_deg,pitch_deg,yaw_deg,yaw_ref_deg,saturated";
  for (int i = 0; i < n; ++i) f << ",u" << i;
  f << '\n';
  f.precision(9);
  for (const SimSample& s : result.samples) {
    f << s.t << ',' << s.x(0) << ',' << s.x(1) << ',' << s.x(2) << ',' << s.x_ref(0) << ',' << s.x_ref(1) << ','
      << s.x_ref(2) << ',' << s.rpy_deg(0) << ',' << s.rpy_deg(1) << ',' << s.rpy_deg(2) << ',' << s.yaw_ref_deg
      << ',' << (s.saturated ? 1 : 0);
    for (int i = 0; i < n; ++i) f << ',' << s.u(i);
    f << '\n';
  }
  if (!f) throw InputError("--csv: cannot write '" + path + "'");
}

}  // namespace dodeca::sim
