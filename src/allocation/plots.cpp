// Cairo drawings of Figs. 8-10 (drawn directly, independent of the render module).
#include "plots.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "dodeca/status.hpp"

namespace dodeca::allocation::detail {
namespace {

constexpr double kW = 760, kH = 480;  // line-plot size (points)
constexpr double kMarginL = 70, kMarginR = 150, kMarginT = 40, kMarginB = 50;

const double kColors[][3] = {{0.12, 0.47, 0.71}, {1.0, 0.5, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                             {0.58, 0.4, 0.74},  {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.5, 0.5, 0.5}};

using Draw = std::function<void(cairo_t*)>;

void emit(const std::filesystem::path& base, double w, double h, const Draw& draw) {
  const std::string svg = base.string() + ".svg", png = base.string() + ".png";
  cairo_surface_t* s = cairo_svg_surface_create(svg.c_str(), w, h);
  cairo_t* cr = cairo_create(s);
  draw(cr);
  cairo_destroy(cr);
  cairo_surface_finish(s);
  const bool ok_svg = cairo_surface_status(s) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(s);
  cairo_surface_t* im = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(w), static_cast<int>(h));
  cr = cairo_create(im);
  draw(cr);
  cairo_destroy(cr);
  const bool ok_png = cairo_surface_write_to_png(im, png.c_str()) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(im);
  if (!ok_svg || !ok_png) throw InputError("cannot write picture '" + base.string() + ".{svg,png}'");
}

void text(cairo_t* cr, double x, double y, const std::string& t, double size, double align = 0.0) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, t.c_str(), &e);
  cairo_move_to(cr, x - align * e.width, y);
  cairo_show_text(cr, t.c_str());
}

std::string num(double v) {
  std::ostringstream o;
  o.precision(3);
  o << v;
  return o.str();
}

}  // namespace

void line_plot(const std::filesystem::path& base, const std::string& title, const std::string& xlabel,
               const std::string& ylabel, const std::vector<Series>& series, const std::vector<HLine>& hlines) {
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = 0.0, ymax = -xmin;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      if (std::isfinite(s.y[i])) ymax = std::max(ymax, s.y[i]);
    }
  for (const auto& h : hlines) ymax = std::max(ymax, h.y);
  // Power curves sit in a narrow band: zoom on it when all values are far from 0.
  double ylo = std::numeric_limits<double>::infinity();
  for (const auto& s : series)
    for (double y : s.y) ylo = std::min(ylo, y);
  for (const auto& h : hlines) ylo = std::min(ylo, h.y);
  if (ylo > 0.5 * ymax) ymin = ylo - 0.1 * (ymax - ylo + 1e-12 * ymax);
  if (!(ymax > ymin)) ymax = ymin + 1.0;
  ymax += 0.05 * (ymax - ymin);
  const double lx0 = std::log10(xmin), lx1 = std::log10(xmax);
  const double pw = kW - kMarginL - kMarginR, ph = kH - kMarginT - kMarginB;
  auto X = [&](double x) { return kMarginL + (std::log10(x) - lx0) / (lx1 - lx0) * pw; };
  auto Y = [&](double y) { return kMarginT + ph - (y - ymin) / (ymax - ymin) * ph; };
  emit(base, kW, kH, [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    text(cr, kW / 2, 22, title, 14, 0.5);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, kMarginL, kMarginT, pw, ph);
    cairo_stroke(cr);
    for (int e = static_cast<int>(std::ceil(lx0 - 1e-9)); e <= static_cast<int>(std::floor(lx1 + 1e-9)); ++e) {
      const double x = X(std::pow(10.0, e));
      cairo_move_to(cr, x, kMarginT + ph);
      cairo_line_to(cr, x, kMarginT + ph + 5);
      cairo_stroke(cr);
      text(cr, x, kMarginT + ph + 18, num(std::pow(10.0, e)), 11, 0.5);
    }
    for (int k = 0; k <= 5; ++k) {
      const double y = ymin + k * (ymax - ymin) / 5;
      cairo_move_to(cr, kMarginL - 5, Y(y));
      cairo_line_to(cr, kMarginL, Y(y));
      cairo_stroke(cr);
      text(cr, kMarginL - 8, Y(y) + 4, num(y), 11, 1.0);
    }
    text(cr, kMarginL + pw / 2, kH - 12, xlabel, 12, 0.5);
    cairo_save(cr);
    cairo_translate(cr, 18, kMarginT + ph / 2);
    cairo_rotate(cr, -M_PI / 2);
    text(cr, 0, 0, ylabel, 12, 0.5);
    cairo_restore(cr);
    int idx = 0;
    for (const auto& s : series) {
      const auto* c = kColors[idx % 8];
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      cairo_set_line_width(cr, 2);
      bool first = true;
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.y[i])) continue;
        if (first) cairo_move_to(cr, X(s.x[i]), Y(s.y[i])); else cairo_line_to(cr, X(s.x[i]), Y(s.y[i]));
        first = false;
      }
      cairo_stroke(cr);
      cairo_move_to(cr, kW - kMarginR + 10, kMarginT + 15 + 18 * idx);
      cairo_line_to(cr, kW - kMarginR + 35, kMarginT + 15 + 18 * idx);
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      text(cr, kW - kMarginR + 40, kMarginT + 19 + 18 * idx, s.name, 11);
      ++idx;
    }
    for (const auto& h : hlines) {
      const double dash[] = {h.dash == 1 ? 8.0 : 2.0, 4.0};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      cairo_set_line_width(cr, 1.5);
      cairo_move_to(cr, kMarginL, Y(h.y));
      cairo_line_to(cr, kMarginL + pw, Y(h.y));
      cairo_stroke(cr);
      cairo_move_to(cr, kW - kMarginR + 10, kMarginT + 15 + 18 * idx);
      cairo_line_to(cr, kW - kMarginR + 35, kMarginT + 15 + 18 * idx);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      text(cr, kW - kMarginR + 40, kMarginT + 19 + 18 * idx, h.name, 11);
      ++idx;
    }
  });
}

void polytope_grid(const std::filesystem::path& base, const std::string& title,
                   const std::vector<ReachableProjection>& sets) {
  constexpr double kCell = 300, kTop = 40, kLeft = 110;
  const double w = kLeft + 2 * kCell, h = kTop + kCell * static_cast<double>(std::max<std::size_t>(1, sets.size()));
  // View: azimuth 35°, elevation 25° (orthographic).
  const double az = 35 * M_PI / 180, el = 25 * M_PI / 180;
  const Eigen::Vector3d right(std::cos(az), std::sin(az), 0);
  const Eigen::Vector3d view(-std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el));  // towards viewer
  const Eigen::Vector3d up = view.cross(right).normalized() * -1.0;
  const Eigen::Vector3d light = (view + Eigen::Vector3d(0.3, -0.2, 0.6)).normalized();
  std::array<double, 2> extent{0, 0};
  for (const auto& s : sets) {
    if (!s.valid) continue;
    extent[0] = std::max(extent[0], s.thrust_points.cwiseAbs().maxCoeff());
    extent[1] = std::max(extent[1], s.torque_points.cwiseAbs().maxCoeff());
  }
  emit(base, w, h, [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    text(cr, w / 2, 22, title, 13, 0.5);
    for (std::size_t row = 0; row < sets.size(); ++row) {
      const auto& s = sets[row];
      const double cy = kTop + kCell * (static_cast<double>(row) + 0.5);
      cairo_set_source_rgb(cr, 0, 0, 0);
      text(cr, 8, cy, s.label, 12);
      if (!s.valid) continue;
      for (int col = 0; col < 2; ++col) {
        const Eigen::MatrixXd& P = col == 0 ? s.thrust_points : s.torque_points;
        const Hull& H = col == 0 ? s.thrust_hull : s.torque_hull;
        const double cx = kLeft + kCell * (col + 0.5);
        const double sc = 0.42 * kCell / (std::sqrt(3.0) * std::max(extent[static_cast<std::size_t>(col)], 1e-12));
        auto proj = [&](const Eigen::Vector3d& p) { return std::array<double, 2>{cx + sc * p.dot(right), cy - sc * p.dot(up)}; };
        // Axes.
        const char* labels[2][3] = {{"fx", "fy", "fz"}, {"tx", "ty", "tz"}};
        for (int a = 0; a < 3; ++a) {
          Eigen::Vector3d e = Eigen::Vector3d::Zero();
          e(a) = extent[static_cast<std::size_t>(col)] * 1.1;
          const auto o = proj(Eigen::Vector3d::Zero()), q = proj(e);
          cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
          cairo_set_line_width(cr, 0.8);
          cairo_move_to(cr, o[0], o[1]);
          cairo_line_to(cr, q[0], q[1]);
          cairo_stroke(cr);
          text(cr, q[0] + 2, q[1], labels[col][a], 10);
        }
        // Facets, back to front, Lambert shading.
        std::vector<std::pair<double, std::size_t>> order;
        for (std::size_t f = 0; f < H.facet_vertices.size(); ++f) {
          double depth = 0;
          for (int v : H.facet_vertices[f]) depth += P.col(v).dot(view);
          order.push_back({depth / static_cast<double>(H.facet_vertices[f].size()), f});
        }
        std::sort(order.begin(), order.end());
        for (const auto& [depth, f] : order) {
          const Eigen::Vector3d nrm = H.normals.col(static_cast<Eigen::Index>(f));
          const double shade = 0.35 + 0.6 * std::max(0.0, nrm.dot(light));
          bool first = true;
          for (int v : H.facet_vertices[f]) {
            const auto q = proj(P.col(v));
            if (first) cairo_move_to(cr, q[0], q[1]); else cairo_line_to(cr, q[0], q[1]);
            first = false;
          }
          cairo_close_path(cr);
          cairo_set_source_rgba(cr, 0.25 * shade, 0.45 * shade, 0.9 * shade, 0.85);
          cairo_fill_preserve(cr);
          cairo_set_source_rgba(cr, 0.1, 0.1, 0.2, 0.3);
          cairo_set_line_width(cr, 0.3);
          cairo_stroke(cr);
        }
      }
    }
  });
}

}  // namespace dodeca::allocation::detail
