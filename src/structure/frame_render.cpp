#include "dodeca/structure/frame_render.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

namespace dodeca::structure {

namespace {

/// Margin around the drawing, fraction of the picture size.
constexpr double kMargin = 0.08;
/// Colour of unloaded members / of the undeformed frame (RGB).
constexpr double kIdle = 0.78;
constexpr double kGhost = 0.86;
/// Arrow length of the largest applied force, fraction of the frame size.
constexpr double kArrowFraction = 0.18;

struct Projector {
  Vector3 right, up;  // screen axes in the body frame
  double scale = 1.0, cx = 0.0, cy = 0.0, w = 0.0, h = 0.0;
  [[nodiscard]] std::array<double, 2> operator()(const Vector3& p) const {
    return {w / 2 + scale * (p.dot(right) - cx), h / 2 - scale * (p.dot(up) - cy)};
  }
};

}  // namespace

std::string FrameRenderOptions::validate() const {
  std::ostringstream os;
  if (width_px < 64 || width_px > 8192) os << "render.width_px: must be in [64, 8192], got " << width_px;
  else if (height_px < 64 || height_px > 8192) os << "render.height_px: must be in [64, 8192], got " << height_px;
  else if (!(deformation_fraction >= 0.0 && deformation_fraction <= 1.0))
    os << "render.deformation_fraction: must be in [0, 1], got " << deformation_fraction;
  else if (!std::isfinite(azimuth_deg) || !std::isfinite(elevation_deg))
    os << "render: view angles must be finite";
  return os.str();
}

void render_frame(const std::string& path, const Frame& frame, const FrameFields& fields,
                  const FrameRenderOptions& o) {
  if (auto why = o.validate(); !why.empty()) throw InputError(why);
  const int nj = frame.num_joints();
  const int nm = frame.num_members();
  if (fields.displacement.size() != 0 && (fields.displacement.rows() != 3 || fields.displacement.cols() != nj))
    throw InputError("fields.displacement: expected 3 x " + std::to_string(nj));
  if (fields.force.size() != 0 && (fields.force.rows() != 3 || fields.force.cols() != nj))
    throw InputError("fields.force: expected 3 x " + std::to_string(nj));
  if (fields.axial_load.size() != 0 && fields.axial_load.size() != nm)
    throw InputError("fields.axial_load: expected size " + std::to_string(nm));
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".svg")
    throw InputError("render: file '" + path + "': extension must be .png or .svg, got '" + ext + "'");

  // View.
  constexpr double deg = std::numbers::pi / 180.0;
  const double az = o.azimuth_deg * deg, el = o.elevation_deg * deg;
  const Vector3 view(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));  // towards camera
  Projector P;
  P.right = Vector3::UnitZ().cross(view).normalized();
  P.up = view.cross(P.right);
  P.w = o.width_px;
  P.h = o.height_px;
  std::vector<Vector3> X(static_cast<std::size_t>(nj)), Y(static_cast<std::size_t>(nj));
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::max()), hi = Vector3::Constant(-std::numeric_limits<double>::max());
  for (int j = 0; j < nj; ++j) {
    X[static_cast<std::size_t>(j)] = joint_m(frame, j);
    lo = lo.cwiseMin(X[static_cast<std::size_t>(j)]);
    hi = hi.cwiseMax(X[static_cast<std::size_t>(j)]);
  }
  const double size = std::max((hi - lo).norm(), 1e-12);
  double dmax = 0.0;
  if (fields.displacement.size() != 0) dmax = fields.displacement.colwise().norm().maxCoeff();
  const double amp = dmax > 0.0 ? o.deformation_fraction * size / dmax : 0.0;
  for (int j = 0; j < nj; ++j) {
    Y[static_cast<std::size_t>(j)] = X[static_cast<std::size_t>(j)];
    if (dmax > 0.0) Y[static_cast<std::size_t>(j)] += amp * fields.displacement.col(j);
  }
  constexpr double kBig = std::numeric_limits<double>::max();
  double umin = kBig, umax = -kBig, vmin = kBig, vmax = -kBig;
  for (const auto* pts : {&X, &Y})
    for (const auto& p : *pts) {
      umin = std::min(umin, p.dot(P.right));
      umax = std::max(umax, p.dot(P.right));
      vmin = std::min(vmin, p.dot(P.up));
      vmax = std::max(vmax, p.dot(P.up));
    }
  P.cx = 0.5 * (umin + umax);
  P.cy = 0.5 * (vmin + vmax);
  P.scale = (1 - 2 * kMargin) * std::min(P.w / std::max(umax - umin, 1e-12), P.h / std::max(vmax - vmin, 1e-12));

  cairo_surface_t* surf = ext == ".svg" ? cairo_svg_surface_create(path.c_str(), P.w, P.h)
                                        : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, o.width_px, o.height_px);
  if (cairo_surface_status(surf) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surf);
    throw InputError("render: cannot write '" + path + "'");
  }
  cairo_t* cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  const double lw = std::max(1.0, 0.004 * std::min(P.w, P.h));
  auto line = [&](const Vector3& a, const Vector3& b) {
    const auto pa = P(a), pb = P(b);
    cairo_move_to(cr, pa[0], pa[1]);
    cairo_line_to(cr, pb[0], pb[1]);
    cairo_stroke(cr);
  };
  if (o.show_undeformed && dmax > 0.0) {
    cairo_set_source_rgb(cr, kGhost, kGhost, kGhost);
    cairo_set_line_width(cr, lw);
    for (const auto& m : frame.members) line(X[static_cast<std::size_t>(m[0])], X[static_cast<std::size_t>(m[1])]);
  }
  // Members back to front (painter's order along the view direction).
  std::vector<int> order(static_cast<std::size_t>(nm));
  for (int i = 0; i < nm; ++i) order[static_cast<std::size_t>(i)] = i;
  auto depth = [&](int i) {
    const auto& m = frame.members[static_cast<std::size_t>(i)];
    return (Y[static_cast<std::size_t>(m[0])] + Y[static_cast<std::size_t>(m[1])]).dot(view);
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return depth(a) < depth(b); });
  const bool coloured = o.colour_by_axial_load && fields.axial_load.size() == nm && nm > 0;
  const double nmax = coloured ? fields.axial_load.cwiseAbs().maxCoeff() : 0.0;
  cairo_set_line_width(cr, 2.0 * lw);
  for (int i : order) {
    const auto& m = frame.members[static_cast<std::size_t>(i)];
    if (coloured && nmax > 0.0) {
      const double N = fields.axial_load[i];
      const double t = std::abs(N) / nmax;  // intensity ∝ |load|
      if (N < 0.0)  // compression: red
        cairo_set_source_rgb(cr, kIdle + t * (0.85 - kIdle), kIdle * (1 - t), kIdle * (1 - t));
      else  // tension: blue
        cairo_set_source_rgb(cr, kIdle * (1 - t), kIdle * (1 - t), kIdle + t * (0.85 - kIdle));
    } else {
      cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    }
    line(Y[static_cast<std::size_t>(m[0])], Y[static_cast<std::size_t>(m[1])]);
  }
  if (o.show_forces && fields.force.size() != 0) {
    const double fmax = fields.force.colwise().norm().maxCoeff();
    if (fmax > 0.0) {
      cairo_set_source_rgb(cr, 0.1, 0.55, 0.1);
      cairo_set_line_width(cr, lw);
      for (int j = 0; j < nj; ++j) {
        const Vector3 f = fields.force.col(j);
        if (f.norm() < 0.05 * fmax) continue;
        const Vector3 tip = Y[static_cast<std::size_t>(j)] + kArrowFraction * size * f / fmax;
        line(Y[static_cast<std::size_t>(j)], tip);
        const auto a = P(Y[static_cast<std::size_t>(j)]), b = P(tip);
        const double ang = std::atan2(b[1] - a[1], b[0] - a[0]);
        const double hl = 3.0 * lw;
        cairo_move_to(cr, b[0], b[1]);
        cairo_line_to(cr, b[0] - hl * std::cos(ang - 0.4), b[1] - hl * std::sin(ang - 0.4));
        cairo_line_to(cr, b[0] - hl * std::cos(ang + 0.4), b[1] - hl * std::sin(ang + 0.4));
        cairo_close_path(cr);
        cairo_fill(cr);
      }
    }
  }
  if (!o.title.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, std::max(10.0, 0.025 * P.h));
    cairo_move_to(cr, 0.02 * P.w, 0.05 * P.h);
    cairo_show_text(cr, o.title.c_str());
  }
  cairo_destroy(cr);
  cairo_status_t st = CAIRO_STATUS_SUCCESS;
  if (ext == ".png") st = cairo_surface_write_to_png(surf, path.c_str());
  cairo_surface_finish(surf);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(surf);
  cairo_surface_destroy(surf);
  if (st != CAIRO_STATUS_SUCCESS) throw InputError("render: cannot write '" + path + "'");
}

}  // namespace dodeca::structure
