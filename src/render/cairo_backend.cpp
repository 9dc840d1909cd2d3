#include "dodeca/render/cairo_backend.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include "dodeca/atomic_file.hpp"
#include "dodeca/status.hpp"

namespace dodeca::render {
namespace {

/// Largest side of a picture, pixels (a 20000² ARGB image is 1.6 GB: beyond that is a typo).
constexpr int kMaxSidePx = 20000;
constexpr const char* kFontFamily = "sans-serif";
/// Width of a text halo relative to the text size.
constexpr double kHaloRelativeWidth = 0.28;

void set_color(cairo_t* cr, const Rgba& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void set_stroke(cairo_t* cr, const Stroke& s) {
  set_color(cr, s.color);
  cairo_set_line_width(cr, s.width_px);
  if (s.dash_px > 0.0) {
    const double dash[2] = {s.dash_px, s.dash_px};
    cairo_set_dash(cr, dash, 2, 0.0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
}

void path_polygon(cairo_t* cr, const std::vector<Vector2>& pts) {
  cairo_new_path(cr);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i == 0) cairo_move_to(cr, pts[i].x(), pts[i].y());
    else cairo_line_to(cr, pts[i].x(), pts[i].y());
  }
  cairo_close_path(cr);
}

class CairoCanvas final : public Canvas {
 public:
  explicit CairoCanvas(cairo_t* cr) : cr_(cr) {
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  }

  void line(const Vector2& a, const Vector2& b, const Stroke& stroke) override {
    cairo_new_path(cr_);
    cairo_move_to(cr_, a.x(), a.y());
    cairo_line_to(cr_, b.x(), b.y());
    set_stroke(cr_, stroke);
    cairo_stroke(cr_);
  }

  void polygon(const std::vector<Vector2>& pts, const std::optional<Rgba>& fill,
               const std::optional<Stroke>& stroke) override {
    if (pts.size() < 2) return;
    path_polygon(cr_, pts);
    if (fill) {
      set_color(cr_, *fill);
      if (stroke) cairo_fill_preserve(cr_);
      else cairo_fill(cr_);
    }
    if (stroke) {
      set_stroke(cr_, *stroke);
      cairo_stroke(cr_);
    }
    cairo_new_path(cr_);
  }

  void hatch(const std::vector<Vector2>& a, const std::vector<Vector2>& b, const HatchStyle& st) override {
    if (a.size() < 3 || b.size() < 3) return;
    cairo_save(cr_);
    path_polygon(cr_, a);
    cairo_clip(cr_);
    path_polygon(cr_, b);
    cairo_clip(cr_);
    double x0, y0, x1, y1;
    cairo_clip_extents(cr_, &x0, &y0, &x1, &y1);
    if (st.fill) {
      set_color(cr_, *st.fill);
      cairo_paint(cr_);
    }
    // 45° lines x − y = c, spaced st.spacing_px apart horizontally, covering the clip extents.
    set_stroke(cr_, Stroke{st.line_color, st.width_px, 0.0});
    cairo_new_path(cr_);
    const double span = (x1 - x0) + (y1 - y0);
    const double spacing = std::max(st.spacing_px, 1.0);
    for (double c = std::floor((x0 - y1) / spacing) * spacing; c <= x1 - y0; c += spacing) {
      cairo_move_to(cr_, c + y0, y0);
      cairo_line_to(cr_, c + y0 + span, y0 + span);
    }
    cairo_stroke(cr_);
    cairo_restore(cr_);
    if (st.outline) {
      // The boundary of a ∩ b: the part of ∂b inside a and the part of ∂a inside b.
      for (int k = 0; k < 2; ++k) {
        cairo_save(cr_);
        path_polygon(cr_, k == 0 ? a : b);
        cairo_clip(cr_);
        path_polygon(cr_, k == 0 ? b : a);
        set_stroke(cr_, *st.outline);
        cairo_stroke(cr_);
        cairo_restore(cr_);
      }
    }
  }

  void text(const Vector2& at, const std::string& s, const TextStyle& st) override {
    select_font(st);
    cairo_text_extents_t te;
    cairo_text_extents(cr_, s.c_str(), &te);
    cairo_font_extents_t fe;
    cairo_font_extents(cr_, &fe);
    double x = at.x();
    if (st.anchor == TextAnchor::kCenter) x -= te.x_advance / 2.0;
    if (st.anchor == TextAnchor::kRight) x -= te.x_advance;
    const double y = at.y() + (fe.ascent - fe.descent) / 2.0;
    cairo_save(cr_);
    if (st.angle_deg != 0.0) {  // rotate about the anchor (y down: counter-clockwise is negative)
      cairo_translate(cr_, at.x(), at.y());
      cairo_rotate(cr_, -st.angle_deg * std::numbers::pi / 180.0);
      cairo_translate(cr_, -at.x(), -at.y());
    }
    cairo_new_path(cr_);
    cairo_move_to(cr_, x, y);
    cairo_text_path(cr_, s.c_str());
    cairo_restore(cr_);  // the path keeps its rotated user-space coordinates
    if (st.halo) {
      set_stroke(cr_, Stroke{*st.halo, kHaloRelativeWidth * st.size_px, 0.0});
      cairo_stroke_preserve(cr_);
    }
    set_color(cr_, st.color);
    cairo_fill(cr_);
  }

  double text_width(const std::string& s, const TextStyle& st) override {
    select_font(st);
    cairo_text_extents_t te;
    cairo_text_extents(cr_, s.c_str(), &te);
    return te.x_advance;
  }

 private:
  void select_font(const TextStyle& st) {
    cairo_select_font_face(cr_, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                           st.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, st.size_px);
  }
  cairo_t* cr_;
};

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

[[noreturn]] void write_failed(const std::string& path, cairo_status_t st) {
  throw InputError("output file '" + path + "': cannot be written (cairo: " + cairo_status_to_string(st) + ")");
}

}  // namespace

ImageFormat image_format_for_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::string lower = ext;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == ".svg") return ImageFormat::kSvg;
  if (lower == ".png") return ImageFormat::kPng;
  throw InputError("output file '" + path + "': unsupported extension '" + ext + "' (expected .svg or .png)");
}

void write_image(const std::string& path, int width_px, int height_px, const Rgba& background,
                 const std::function<void(Canvas&)>& draw) {
  const ImageFormat format = image_format_for_path(path);
  if (width_px < 1 || width_px > kMaxSidePx || height_px < 1 || height_px > kMaxSidePx) {
    throw InputError("image size: must be within [1, " + std::to_string(kMaxSidePx) + "] pixels per side, got " +
                     std::to_string(width_px) + " x " + std::to_string(height_px));
  }
  // cairo writes the temporary file; it replaces `path` only once the picture is complete.
  AtomicFile out(path, /*open_stream=*/false);
  if (!out.ok()) write_failed(path, CAIRO_STATUS_WRITE_ERROR);
  const std::string temp = out.temp_path().string();
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      format == ImageFormat::kSvg ? cairo_svg_surface_create(temp.c_str(), width_px, height_px)
                                  : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    write_failed(path, cairo_surface_status(surface.get()));
  }
  {
    std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
    cairo_set_source_rgba(cr.get(), background.r, background.g, background.b, background.a);
    cairo_paint(cr.get());
    CairoCanvas canvas(cr.get());
    draw(canvas);
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) write_failed(path, cairo_status(cr.get()));
  }
  if (format == ImageFormat::kPng) {
    cairo_surface_flush(surface.get());
    const cairo_status_t st = cairo_surface_write_to_png(surface.get(), temp.c_str());
    if (st != CAIRO_STATUS_SUCCESS) write_failed(path, st);
  } else {
    cairo_surface_finish(surface.get());
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
      write_failed(path, cairo_surface_status(surface.get()));
    }
  }
  surface.reset();  // an SVG surface closes its file here
  if (!out.commit()) write_failed(path, CAIRO_STATUS_WRITE_ERROR);
}

}  // namespace dodeca::render
