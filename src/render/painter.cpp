#include "dodeca/render/painter.hpp"

#include <algorithm>
#include <numeric>

namespace dodeca::render {

Rgba Rgba::hex(std::uint32_t rgb, double alpha) {
  constexpr double kMax = 255.0;
  return {static_cast<double>((rgb >> 16) & 0xFFu) / kMax, static_cast<double>((rgb >> 8) & 0xFFu) / kMax,
          static_cast<double>(rgb & 0xFFu) / kMax, alpha};
}

Rgba Rgba::lighter(double t) const { return {r + (1.0 - r) * t, g + (1.0 - g) * t, b + (1.0 - b) * t, a}; }

void Bounds::extend(const Vector2& p) {
  if (empty) {
    min = max = p;
    empty = false;
    return;
  }
  min = min.cwiseMin(p);
  max = max.cwiseMax(p);
}

void Painter::add(double depth, Primitive p) { items_.push_back({depth, std::move(p)}); }

void Painter::line(double depth, const Vector2& a, const Vector2& b, const Stroke& stroke) {
  add(depth, LinePrim{a, b, stroke});
}

void Painter::polygon(double depth, std::vector<Vector2> points, std::optional<Rgba> fill,
                      std::optional<Stroke> stroke) {
  add(depth, PolygonPrim{std::move(points), fill, stroke});
}

void Painter::hatch(double depth, std::vector<Vector2> region_a, std::vector<Vector2> region_b,
                    const HatchStyle& style) {
  add(depth, HatchPrim{std::move(region_a), std::move(region_b), style});
}

void Painter::text(double depth, const Vector2& at, std::string text, const TextStyle& style) {
  add(depth, TextPrim{at, std::move(text), style});
}

void Painter::arrow(double depth, const Vector2& from, const Vector2& to, const Stroke& stroke, double head) {
  const Vector2 d = to - from;
  const double len = d.norm();
  if (!(len > 0.0)) return;  // an arrow seen end-on has no visible shaft or head
  const Vector2 u = d / len;
  const Vector2 n(-u.y(), u.x());
  const double h = std::min(head, len);
  const Vector2 base = to - h * u;
  constexpr double kHeadHalfWidth = 0.38;  // half-width / length of the head
  line(depth, from, base, stroke);
  polygon(depth, {to, base + kHeadHalfWidth * h * n, base - kHeadHalfWidth * h * n}, stroke.color, std::nullopt);
}

Bounds Painter::bounds() const {
  Bounds b;
  for (const Item& it : items_) {
    std::visit(
        [&b](const auto& p) {
          using T = std::decay_t<decltype(p)>;
          if constexpr (std::is_same_v<T, LinePrim>) {
            b.extend(p.a);
            b.extend(p.b);
          } else if constexpr (std::is_same_v<T, PolygonPrim>) {
            for (const Vector2& q : p.points) b.extend(q);
          } else if constexpr (std::is_same_v<T, HatchPrim>) {
            for (const Vector2& q : p.region_a) b.extend(q);
          } else {
            b.extend(p.at);
          }
        },
        it.primitive);
  }
  return b;
}

std::vector<const Primitive*> Painter::sorted() const {
  std::vector<std::size_t> order(items_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [this](std::size_t a, std::size_t b) { return items_[a].depth < items_[b].depth; });
  std::vector<const Primitive*> out;
  out.reserve(order.size());
  for (std::size_t i : order) out.push_back(&items_[i].primitive);
  return out;
}

void Painter::paint(Canvas& canvas, const Viewport& vp) const {
  auto to_px = [&vp](const std::vector<Vector2>& pts) {
    std::vector<Vector2> out;
    out.reserve(pts.size());
    for (const Vector2& p : pts) out.push_back(vp.to_px(p));
    return out;
  };
  for (const Primitive* prim : sorted()) {
    std::visit(
        [&](const auto& p) {
          using T = std::decay_t<decltype(p)>;
          if constexpr (std::is_same_v<T, LinePrim>) {
            canvas.line(vp.to_px(p.a), vp.to_px(p.b), p.stroke);
          } else if constexpr (std::is_same_v<T, PolygonPrim>) {
            canvas.polygon(to_px(p.points), p.fill, p.stroke);
          } else if constexpr (std::is_same_v<T, HatchPrim>) {
            canvas.hatch(to_px(p.region_a), to_px(p.region_b), p.style);
          } else {
            canvas.text(vp.to_px(p.at), p.text, p.style);
          }
        },
        *prim);
  }
}

}  // namespace dodeca::render
