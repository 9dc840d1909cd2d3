#pragma once
/// @file Painter's-algorithm scene of 2-D primitives, and the drawing back-end interface.
///
/// A `Painter` records primitives in screen coordinates (camera.hpp: x right, y up, scene units),
/// each with a depth (larger = nearer the viewer). `paint` sorts them by ascending depth (stable,
/// so equal depths keep insertion order) and emits them to a `Canvas` through a `Viewport`, which
/// maps screen units to pixels (y down). Line widths, dash lengths and text sizes are in pixels.

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "dodeca/render/camera.hpp"

namespace dodeca::render {

/// A colour with straight (non-premultiplied) alpha, components in [0, 1].
struct Rgba {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;
  /// From 0xRRGGBB.
  [[nodiscard]] static Rgba hex(std::uint32_t rgb, double alpha = 1.0);
  /// The same colour with alpha `alpha`.
  [[nodiscard]] Rgba with_alpha(double alpha) const { return {r, g, b, alpha}; }
  /// Linear blend towards white by `t` in [0, 1] (t = 1 gives white).
  [[nodiscard]] Rgba lighter(double t) const;
};

/// A pen.
struct Stroke {
  Rgba color;
  double width_px = 1.0;
  double dash_px = 0.0;  ///< dash and gap length; 0 = solid
};

/// Horizontal alignment of a text relative to its anchor point (vertically it is centred).
enum class TextAnchor { kLeft, kCenter, kRight };

/// How a text is drawn.
struct TextStyle {
  double size_px = 12.0;
  Rgba color;
  TextAnchor anchor = TextAnchor::kCenter;
  bool bold = false;
  std::optional<Rgba> halo;  ///< an outline behind the glyphs, for legibility over drawings
  double angle_deg = 0.0;    ///< rotation about the anchor, counter-clockwise (90: a vertical axis label)
};

/// Hatching of the intersection of two closed regions (a rotor-disc overlap, fig. 17).
struct HatchStyle {
  Rgba line_color;
  std::optional<Rgba> fill;  ///< optional fill of the intersection under the hatch lines
  double spacing_px = 5.0;
  double width_px = 1.0;
  std::optional<Stroke> outline;  ///< optional outline of the intersection
};

/// A straight segment.
struct LinePrim {
  Vector2 a, b;
  Stroke stroke;
};
/// A closed polygon, filled and/or outlined.
struct PolygonPrim {
  std::vector<Vector2> points;  ///< closed implicitly
  std::optional<Rgba> fill;
  std::optional<Stroke> stroke;
};
/// Hatching of the intersection of two closed polygons.
struct HatchPrim {
  std::vector<Vector2> region_a, region_b;  ///< the hatch covers region_a ∩ region_b
  HatchStyle style;
};
/// A one-line text.
struct TextPrim {
  Vector2 at;
  std::string text;
  TextStyle style;
};
/// Anything the painter can record.
using Primitive = std::variant<LinePrim, PolygonPrim, HatchPrim, TextPrim>;

/// Axis-aligned bounds in screen units.
struct Bounds {
  Vector2 min{0.0, 0.0}, max{0.0, 0.0};
  bool empty = true;
  /// Grows the bounds to contain `p`.
  void extend(const Vector2& p);
  [[nodiscard]] double width() const { return empty ? 0.0 : max.x() - min.x(); }
  [[nodiscard]] double height() const { return empty ? 0.0 : max.y() - min.y(); }
};

/// Screen units -> pixels: px = origin_px + scale_px · (x, −y).
struct Viewport {
  double scale_px = 1.0;
  Vector2 origin_px{0.0, 0.0};
  [[nodiscard]] Vector2 to_px(const Vector2& s) const {
    return {origin_px.x() + scale_px * s.x(), origin_px.y() - scale_px * s.y()};
  }
};

/// A drawing back-end in pixel coordinates (y down). Implemented with cairo (cairo_backend.hpp).
class Canvas {
 public:
  virtual ~Canvas() = default;
  /// Strokes the segment a–b.
  virtual void line(const Vector2& a, const Vector2& b, const Stroke& stroke) = 0;
  /// Fills (if `fill`) then strokes (if `stroke`) the closed polygon.
  virtual void polygon(const std::vector<Vector2>& points, const std::optional<Rgba>& fill,
                       const std::optional<Stroke>& stroke) = 0;
  /// Hatches (and optionally fills and outlines) region_a ∩ region_b.
  virtual void hatch(const std::vector<Vector2>& region_a, const std::vector<Vector2>& region_b,
                     const HatchStyle& style) = 0;
  /// Draws `text` anchored at `at` (vertically centred).
  virtual void text(const Vector2& at, const std::string& text, const TextStyle& style) = 0;
  /// Advance width of `text` in pixels.
  [[nodiscard]] virtual double text_width(const std::string& text, const TextStyle& style) = 0;
};

/// Records depth-tagged primitives and paints them far-to-near (painter's algorithm).
class Painter {
 public:
  /// Records `p` at `depth` (larger = nearer the viewer); the helpers below wrap it.
  void add(double depth, Primitive p);
  void line(double depth, const Vector2& a, const Vector2& b, const Stroke& stroke);
  void polygon(double depth, std::vector<Vector2> points, std::optional<Rgba> fill, std::optional<Stroke> stroke);
  void hatch(double depth, std::vector<Vector2> region_a, std::vector<Vector2> region_b, const HatchStyle& style);
  void text(double depth, const Vector2& at, std::string text, const TextStyle& style);
  /// A shaft from `from` to `to` and a filled triangular head of length `head` (screen units).
  void arrow(double depth, const Vector2& from, const Vector2& to, const Stroke& stroke, double head);

  /// Bounds of every point of every primitive (text: its anchor point only).
  [[nodiscard]] Bounds bounds() const;
  [[nodiscard]] std::size_t size() const noexcept { return items_.size(); }
  /// Primitives in paint order (ascending depth, stable).
  [[nodiscard]] std::vector<const Primitive*> sorted() const;
  /// Emits every primitive, far to near, through `viewport` to `canvas`.
  void paint(Canvas& canvas, const Viewport& viewport) const;

 private:
  struct Item {
    double depth;
    Primitive primitive;
  };
  std::vector<Item> items_;
};

}  // namespace dodeca::render
