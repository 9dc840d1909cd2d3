#include "dodeca/render/rotor_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::render {
namespace {

/// Orthonormal (u, v) spanning the plane perpendicular to unit `n`, with u × v = n.
void plane_basis(const Vector3& n, Vector3& u, Vector3& v) {
  constexpr double kNearlyVertical = 0.9;
  const Vector3 helper = std::abs(n.z()) < kNearlyVertical ? Vector3::UnitZ() : Vector3::UnitX();
  u = helper.cross(n).normalized();
  v = n.cross(u);
}

std::vector<Vector2> ccw(std::vector<Vector2> p) {
  if (signed_area(p) < 0.0) std::reverse(p.begin(), p.end());
  return p;
}

/// Top-view (x, y) projection of the rim.
std::vector<Vector2> top_projection(const std::vector<Vector3>& rim) {
  std::vector<Vector2> out;
  out.reserve(rim.size());
  for (const Vector3& q : rim) out.emplace_back(q.x(), q.y());
  return ccw(std::move(out));
}

}  // namespace

double rotor_disc_radius(const Configuration& c, double propeller_radius_m) {
  if (!(propeller_radius_m > 0.0) || !std::isfinite(propeller_radius_m)) {
    throw InputError("propeller_radius_m: must be a positive finite number, got " + std::to_string(propeller_radius_m));
  }
  return propeller_radius_m / c.params().inradius_m;
}

std::vector<Vector3> rotor_disc_rim(const Configuration& c, int i, double radius, int segments) {
  if (i < 0 || i >= c.size()) {
    throw InputError("module index: must be in [0, " + std::to_string(c.size() - 1) + "], got " + std::to_string(i));
  }
  if (segments < 3) throw InputError("segments: must be >= 3, got " + std::to_string(segments));
  Vector3 u, v;
  plane_basis(c.rotor(i), u, v);
  const Vector3& p = c.position(i);
  std::vector<Vector3> rim;
  rim.reserve(static_cast<std::size_t>(segments));
  for (int k = 0; k < segments; ++k) {
    const double t = 2.0 * std::numbers::pi * k / segments;
    rim.push_back(p + radius * (std::cos(t) * u + std::sin(t) * v));
  }
  return rim;
}

std::string OverlapOptions::validate() const {
  if (!(propeller_radius_m > 0.0) || !std::isfinite(propeller_radius_m)) {
    return "propeller_radius_m: must be a positive finite number, got " + std::to_string(propeller_radius_m);
  }
  if (segments < 8) return "segments: must be >= 8, got " + std::to_string(segments);
  if (!(min_fraction >= 0.0) || !(min_fraction < 1.0)) {
    return "min_fraction: must be in [0, 1), got " + std::to_string(min_fraction);
  }
  return {};
}

double signed_area(const std::vector<Vector2>& p) {
  double a = 0.0;
  const std::size_t n = p.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vector2& q = p[k];
    const Vector2& r = p[(k + 1) % n];
    a += q.x() * r.y() - r.x() * q.y();
  }
  return 0.5 * a;
}

std::vector<Vector2> convex_intersection(const std::vector<Vector2>& a_in, const std::vector<Vector2>& b_in) {
  if (a_in.size() < 3 || b_in.size() < 3) return {};
  std::vector<Vector2> out = ccw(a_in);
  const std::vector<Vector2> clip = ccw(b_in);
  // Sutherland–Hodgman: keep the part of `out` left of each directed edge of the CCW clip polygon.
  for (std::size_t e = 0; e < clip.size() && !out.empty(); ++e) {
    const Vector2& c0 = clip[e];
    const Vector2& c1 = clip[(e + 1) % clip.size()];
    const Vector2 d = c1 - c0;
    auto side = [&](const Vector2& q) { return d.x() * (q.y() - c0.y()) - d.y() * (q.x() - c0.x()); };
    std::vector<Vector2> next;
    next.reserve(out.size() + 1);
    for (std::size_t k = 0; k < out.size(); ++k) {
      const Vector2& s = out[k];
      const Vector2& t = out[(k + 1) % out.size()];
      const double ss = side(s), st = side(t);
      if (ss >= 0.0) next.push_back(s);
      if ((ss >= 0.0) != (st >= 0.0)) next.push_back(s + (ss / (ss - st)) * (t - s));
    }
    out = std::move(next);
  }
  if (out.size() < 3) return {};
  return out;
}

std::vector<RotorOverlap> rotor_overlaps(const Configuration& c, const OverlapOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) throw InputError(why);
  const double r = rotor_disc_radius(c, options.propeller_radius_m);
  const int n = c.size();
  std::vector<std::vector<Vector2>> ellipses;
  std::vector<double> areas;
  for (int i = 0; i < n; ++i) {
    ellipses.push_back(top_projection(rotor_disc_rim(c, i, r, options.segments)));
    areas.push_back(signed_area(ellipses.back()));
  }
  const double unit_m2 = c.params().inradius_m * c.params().inradius_m;
  std::vector<RotorOverlap> out;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Vector3 d = c.position(j) - c.position(i);
      // Each ellipse lies within the circle of radius r about its centre.
      if (std::hypot(d.x(), d.y()) >= 2.0 * r) continue;
      const double area = std::abs(signed_area(convex_intersection(ellipses[static_cast<std::size_t>(i)],
                                                                   ellipses[static_cast<std::size_t>(j)])));
      const double fraction = area / std::min(areas[static_cast<std::size_t>(i)], areas[static_cast<std::size_t>(j)]);
      if (fraction <= options.min_fraction) continue;
      out.push_back({i, j, fraction, area * unit_m2, d.z() * c.params().inradius_m});
    }
  }
  return out;
}

}  // namespace dodeca::render
