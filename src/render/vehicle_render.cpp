#include "dodeca/render/vehicle_render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/status.hpp"

namespace dodeca::render {
namespace {

// Pixel sizes below are for a 900 px wide picture and scale with the width (within limits).
constexpr double kReferenceWidthPx = 900.0;
constexpr double kMinSizeScale = 0.55;
constexpr double kMaxSizeScale = 2.5;
constexpr int kMinWidthPx = 200;
constexpr int kMaxWidthPx = 8000;
constexpr int kDiscSegments = 144;
constexpr double kMarginPx = 20.0;
constexpr double kHeaderPx = 62.0;
constexpr double kFooterPx = 50.0;
/// Largest picture height relative to its width (very tall vehicles are scaled down).
constexpr double kMaxAspect = 1.4;
/// Space kept around the vehicle, inradius units (labels stick out of the frames).
constexpr double kContentPadding = 0.35;
/// A thrust arrow whose projection is shorter than this fraction of its length is drawn end-on.
constexpr double kEndOnFraction = 0.2;
/// A scale bar may be this much longer than its target length.
constexpr double kScaleBarSlack = 1.25;
/// Depth offsets that order primitives of one module (inradius units, far below any geometry).
constexpr double kDepthNudge = 1e-6;
constexpr double kLabelDepth = std::numeric_limits<double>::max();

/// For each edge of D, the two faces that contain it.
const std::array<std::array<int, 2>, geometry::kNumEdges>& edge_faces() {
  static const auto table = [] {
    const auto& D = geometry::dodecahedron();
    std::array<std::array<int, 2>, geometry::kNumEdges> t{};
    for (int e = 0; e < geometry::kNumEdges; ++e) {
      int found = 0;
      for (int f = 0; f < geometry::kNumFaces && found < 2; ++f) {
        const auto& face = D.faces[static_cast<std::size_t>(f)];
        const auto has = [&face](int v) { return std::find(face.begin(), face.end(), v) != face.end(); };
        if (has(D.edges[static_cast<std::size_t>(e)][0]) && has(D.edges[static_cast<std::size_t>(e)][1])) {
          t[static_cast<std::size_t>(e)][static_cast<std::size_t>(found++)] = f;
        }
      }
    }
    return t;
  }();
  return table;
}

std::vector<Vector2> project_all(const Camera& cam, const std::vector<Vector3>& pts) {
  std::vector<Vector2> out;
  out.reserve(pts.size());
  for (const Vector3& p : pts) out.push_back(cam.project(p));
  return out;
}

std::vector<Vector2> circle(const Vector2& c, double radius, int segments) {
  std::vector<Vector2> out;
  for (int k = 0; k < segments; ++k) {
    const double t = 2.0 * std::numbers::pi * k / segments;
    out.emplace_back(c.x() + radius * std::cos(t), c.y() + radius * std::sin(t));
  }
  return out;
}

double size_scale(const RenderOptions& o) {
  return std::clamp(o.width_px / kReferenceWidthPx, kMinSizeScale, kMaxSizeScale);
}

std::string fmt_fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

/// The vehicle itself (frames, discs, arrows, overlaps, labels) in screen units.
Painter build_vehicle(const Configuration& c, const RenderOptions& o, const Camera& cam,
                      const std::vector<RotorOverlap>& overlaps) {
  const auto& D = geometry::dodecahedron();
  const auto& faces_of = edge_faces();
  const Palette& pal = o.palette;
  const double s = size_scale(o);
  const double r = rotor_disc_radius(c, o.propeller_radius_m);
  const Vector3 toward = cam.toward_viewer();
  const Stroke front_edge{pal.frame, 1.7 * s};
  const Stroke back_edge{pal.frame_back, 1.0 * s};
  Painter P;
  std::vector<std::vector<Vector2>> discs;
  for (int i = 0; i < c.size(); ++i) {
    const Vector3& p = c.position(i);
    // Frame: an edge is "back" when both faces through it face away from the viewer.
    for (int e = 0; e < geometry::kNumEdges; ++e) {
      const auto& ed = D.edges[static_cast<std::size_t>(e)];
      const Vector3 a = D.vertices[static_cast<std::size_t>(ed[0])] + p;
      const Vector3 b = D.vertices[static_cast<std::size_t>(ed[1])] + p;
      const auto& f = faces_of[static_cast<std::size_t>(e)];
      const bool back = D.face_normals[static_cast<std::size_t>(f[0])].dot(toward) < 0.0 &&
                        D.face_normals[static_cast<std::size_t>(f[1])].dot(toward) < 0.0;
      P.line(cam.depth(0.5 * (a + b)), cam.project(a), cam.project(b), back ? back_edge : front_edge);
    }
    // Rotor disc, coloured by spin.
    const Rgba col = c.spin(i) > 0.0 ? pal.cw : pal.ccw;
    std::vector<Vector2> disc = project_all(cam, rotor_disc_rim(c, i, r, kDiscSegments));
    const double dp = cam.depth(p);
    P.polygon(dp, disc, col.with_alpha(pal.disc_alpha), Stroke{col, 1.5 * s});
    discs.push_back(std::move(disc));
    P.polygon(dp + kDepthNudge, circle(cam.project(p), 0.07, 24), col, Stroke{pal.frame, 0.8 * s});
    // Thrust direction η.
    const Vector3& eta = c.rotor(i);
    const double L = o.thrust_arrow_length;
    const Vector2 from = cam.project(p);
    const Vector2 to = cam.project(p + L * eta);
    const Stroke arrow{pal.thrust, 2.2 * s};
    if ((to - from).norm() < kEndOnFraction * L) {
      // End-on: ⊙ pointing at the viewer, ⊗ pointing away.
      const double depth = cam.depth(p + L * eta);
      const double rad = 0.12;
      P.polygon(depth, circle(to, rad, 32), pal.background.with_alpha(0.85), arrow);
      if (eta.dot(toward) > 0.0) {
        P.polygon(depth, circle(to, 0.05, 16), pal.thrust, std::nullopt);
      } else {
        const double k = rad * std::numbers::sqrt2 / 2.0;
        P.line(depth, to + Vector2(-k, -k), to + Vector2(k, k), arrow);
        P.line(depth, to + Vector2(-k, k), to + Vector2(k, -k), arrow);
      }
    } else {
      P.arrow(cam.depth(p + 0.75 * L * eta), from, to, arrow, 0.24);
    }
  }
  // Rotor-disc overlaps (fig. 17): hatched over the upper of the two discs.
  if (o.view == View::kTop) {
    for (const RotorOverlap& ov : overlaps) {
      const double depth = std::max(cam.depth(c.position(ov.i)), cam.depth(c.position(ov.j))) + 2.0 * kDepthNudge;
      HatchStyle hs{pal.overlap.with_alpha(0.7), std::nullopt, 6.0 * s, 0.9 * s,
                    Stroke{pal.overlap, 1.3 * s}};
      P.hatch(depth, discs[static_cast<std::size_t>(ov.i)], discs[static_cast<std::size_t>(ov.j)], hs);
    }
  }
  // Module indices; modules that project to the same point share one label ("3/12").
  if (o.labels) {
    std::map<std::pair<long, long>, std::pair<Vector2, std::string>> groups;
    constexpr double kSamePoint = 1e3;  // label positions are merged on a 1e-3 grid
    for (int i = 0; i < c.size(); ++i) {
      const Vector2 q = cam.project(c.position(i));
      auto key = std::make_pair(std::lround(q.x() * kSamePoint), std::lround(q.y() * kSamePoint));
      auto [it, inserted] = groups.try_emplace(key, q, std::to_string(i));
      if (!inserted) it->second.second.append("/").append(std::to_string(i));
    }
    const TextStyle ts{14.0 * s, pal.text, TextAnchor::kLeft, true, pal.background.with_alpha(0.92)};
    for (const auto& [key, g] : groups) P.text(kLabelDepth, g.first + Vector2(0.14, -0.30), g.second, ts);
  }
  return P;
}

VehicleLayout layout_for(const Bounds& content, const RenderOptions& o, const Camera& cam) {
  VehicleLayout L;
  L.camera = cam;
  const double s = size_scale(o);
  const double margin = kMarginPx * s;
  const double header = o.decorations ? kHeaderPx * s : 0.0;
  const double footer = o.decorations ? kFooterPx * s : 0.0;
  const double bw = content.width() + 2.0 * kContentPadding;
  const double bh = content.height() + 2.0 * kContentPadding;
  const double avail_w = o.width_px - 2.0 * margin;
  double scale = avail_w / bw;
  if (bh * scale > kMaxAspect * o.width_px) scale = kMaxAspect * o.width_px / bh;
  L.width_px = o.width_px;
  L.height_px = static_cast<int>(std::ceil(margin + header + bh * scale + footer + margin));
  L.viewport.scale_px = scale;
  const double left = margin + 0.5 * (avail_w - bw * scale);
  L.viewport.origin_px = Vector2(left + scale * (kContentPadding - content.min.x()),
                                 margin + header + scale * (content.max.y() + kContentPadding));
  return L;
}

/// 1-2-5 length in metres whose bar is closest to `target_px` without exceeding it by far.
double nice_length_m(double metres_per_px, double target_px) {
  const double raw = target_px * metres_per_px;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double best = decade;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * decade <= raw * kScaleBarSlack) best = m * decade;
  }
  return best;
}

std::string metres_text(double m) {
  if (m < 1.0) return fmt_fixed(m * 100.0, m * 100.0 < 10.0 ? 1 : 0) + " cm";
  return fmt_fixed(m, m < 10.0 && std::abs(m - std::round(m)) > 0.0 ? 1 : 0) + " m";
}

std::string view_description(const RenderOptions& o) {
  switch (o.view) {
    case View::kTop: return "top view (looking down \xE2\x88\x92z, +x right, +y up)";
    case View::kFront: return "front view (looking along +y, +x right, +z up)";
    case View::kIso: break;
  }
  return "iso view (viewer azimuth " + fmt_fixed(kIsoAzimuthDeg, 0) + "\xC2\xB0, elevation " +
         fmt_fixed(kIsoElevationDeg, 0) + "\xC2\xB0)";
}

/// Title (name, modules, layers) and subtitle (view, rotor overlaps), top-left.
void draw_title(Canvas& cv, const Configuration& c, const RenderOptions& o, const std::vector<RotorOverlap>& overlaps) {
  const Palette& pal = o.palette;
  const double s = size_scale(o);
  const double margin = kMarginPx * s;
  const std::string title = o.title.empty() ? c.name() : o.title;
  const std::string counts = std::to_string(c.size()) + (c.size() == 1 ? " module" : " modules") + ", " +
                             std::to_string(c.num_layers()) + (c.num_layers() == 1 ? " layer" : " layers");
  const TextStyle ts_title{19.0 * s, pal.text, TextAnchor::kLeft, true, std::nullopt};
  const TextStyle ts_counts{15.0 * s, pal.muted_text, TextAnchor::kLeft, false, std::nullopt};
  const TextStyle ts_sub{12.0 * s, pal.muted_text, TextAnchor::kLeft, false, std::nullopt};
  const double ty = margin + 10.0 * s;
  cv.text({margin, ty}, title, ts_title);
  const double tw = cv.text_width(title, ts_title);
  cv.text({margin + tw + 10.0 * s, ty}, "\xE2\x80\x94 " + counts, ts_counts);
  std::string sub = view_description(o);
  if (o.view == View::kTop) {
    sub += overlaps.empty() ? " \xC2\xB7 no rotor-disc overlap"
                            : " \xC2\xB7 " + std::to_string(overlaps.size()) + " overlapping rotor pair" +
                                  (overlaps.size() == 1 ? "" : "s");
  }
  cv.text({margin, ty + 24.0 * s}, sub, ts_sub);
}

/// Axis triad in the top-right corner, drawn far-to-near.
void draw_axis_triad(Canvas& cv, const RenderOptions& o, const VehicleLayout& L) {
  const Palette& pal = o.palette;
  const double s = size_scale(o);
  const double margin = kMarginPx * s;
  const Vector2 o_px(L.width_px - margin - 40.0 * s, margin + 30.0 * s);
  const double len = 30.0 * s;
  const std::array<const char*, 3> names{"x", "y", "z"};
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return L.camera.depth(Vector3::Unit(a)) < L.camera.depth(Vector3::Unit(b));
  });
  const TextStyle ts_axis{11.0 * s, pal.muted_text, TextAnchor::kCenter, true, std::nullopt};
  for (int k : order) {
    const Vector2 d = L.camera.project(Vector3::Unit(k));
    const Vector2 dir(d.x(), -d.y());
    const Stroke st{pal.muted_text, 1.4 * s};
    if (dir.norm() < kEndOnFraction) {
      const bool toward = L.camera.depth(Vector3::Unit(k)) > 0.0;
      cv.polygon(circle(o_px, 4.5 * s, 24), pal.background, st);
      if (toward) {
        cv.polygon(circle(o_px, 1.6 * s, 12), pal.muted_text, std::nullopt);
      } else {
        const double k = 3.2 * s;
        cv.line(o_px + Vector2(-k, -k), o_px + Vector2(k, k), st);
        cv.line(o_px + Vector2(-k, k), o_px + Vector2(k, -k), st);
      }
      cv.text(o_px + Vector2(-11.0 * s, -9.0 * s), names[static_cast<std::size_t>(k)], ts_axis);
      continue;
    }
    const Vector2 tip = o_px + len * dir;
    cv.line(o_px, tip, st);
    cv.text(o_px + (len + 8.0 * s) * dir.normalized() * std::max(dir.norm(), 0.6), names[static_cast<std::size_t>(k)],
            ts_axis);
  }
}

/// Legend, bottom-left: rotor discs, thrust arrow, frame, rotor overlap (top view).
void draw_vehicle_legend(Canvas& cv, const RenderOptions& o, double ly) {
  const Palette& pal = o.palette;
  const double s = size_scale(o);
  const TextStyle ts_leg{12.0 * s, pal.text, TextAnchor::kLeft, false, std::nullopt};
  double x = kMarginPx * s;
  auto label = [&](double swatch_px, const std::string& text) {
    x += swatch_px;
    cv.text({x, ly}, text, ts_leg);
    x += cv.text_width(text, ts_leg) + 18.0 * s;
  };
  for (const auto& [col, name] : {std::pair{pal.cw, "CW rotor"}, std::pair{pal.ccw, "CCW rotor"}}) {
    cv.polygon(circle({x + 8.0 * s, ly}, 8.0 * s, 32), col.with_alpha(pal.disc_alpha), Stroke{col, 1.5 * s});
    label(22.0 * s, name);
  }
  const Vector2 a(x, ly), b(x + 24.0 * s, ly);
  cv.line(a, b - Vector2(7.0 * s, 0.0), Stroke{pal.thrust, 2.2 * s});
  cv.polygon({b, b + Vector2(-8.0 * s, 3.5 * s), b + Vector2(-8.0 * s, -3.5 * s)}, pal.thrust, std::nullopt);
  label(30.0 * s, "thrust \xCE\xB7");
  cv.line({x, ly - 4.0 * s}, {x + 18.0 * s, ly - 4.0 * s}, Stroke{pal.frame, 1.7 * s});
  cv.line({x, ly + 4.0 * s}, {x + 18.0 * s, ly + 4.0 * s}, Stroke{pal.frame_back, 1.0 * s});
  label(24.0 * s, "frame (near / far)");
  if (o.view == View::kTop) {
    const std::vector<Vector2> sq{{x, ly - 8.0 * s}, {x + 16.0 * s, ly - 8.0 * s}, {x + 16.0 * s, ly + 8.0 * s},
                                  {x, ly + 8.0 * s}};
    cv.hatch(sq, sq,
             HatchStyle{pal.overlap.with_alpha(0.7), std::nullopt, 4.0 * s, 0.9 * s,
                        Stroke{pal.overlap, 1.3 * s}});
    x += 22.0 * s;
    cv.text({x, ly}, "rotor overlap", ts_leg);
  }
}

/// Scale bar in metres, bottom-right.
void draw_scale_bar(Canvas& cv, const Configuration& c, const RenderOptions& o, const VehicleLayout& L, double ly) {
  const Palette& pal = o.palette;
  const double s = size_scale(o);
  const double metres_per_px = c.params().inradius_m / L.viewport.scale_px;
  const double len_m = nice_length_m(metres_per_px, 150.0 * s);
  const double len_px = len_m / metres_per_px;
  const double x1 = L.width_px - kMarginPx * s;
  const double x0 = x1 - len_px;
  const Stroke bar{pal.text, 2.0 * s};
  cv.line({x0, ly + 4.0 * s}, {x1, ly + 4.0 * s}, bar);
  cv.line({x0, ly - 1.0 * s}, {x0, ly + 9.0 * s}, bar);
  cv.line({x1, ly - 1.0 * s}, {x1, ly + 9.0 * s}, bar);
  const TextStyle ts_bar{12.0 * s, pal.text, TextAnchor::kCenter, false, std::nullopt};
  cv.text({0.5 * (x0 + x1), ly - 9.0 * s}, metres_text(len_m), ts_bar);
}

/// Title, axis triad, legend and scale bar, in pixels.
void draw_decorations(Canvas& cv, const Configuration& c, const RenderOptions& o, const VehicleLayout& L,
                      const std::vector<RotorOverlap>& overlaps) {
  const double s = size_scale(o);
  const double ly = L.height_px - kMarginPx * s - 14.0 * s;
  draw_title(cv, c, o, overlaps);
  draw_axis_triad(cv, o, L);
  draw_vehicle_legend(cv, o, ly);
  draw_scale_bar(cv, c, o, L, ly);
}

}  // namespace

std::string RenderOptions::validate() const {
  if (width_px < kMinWidthPx || width_px > kMaxWidthPx) {
    return "width: must be within [" + std::to_string(kMinWidthPx) + ", " + std::to_string(kMaxWidthPx) +
           "] pixels, got " + std::to_string(width_px);
  }
  if (!(propeller_radius_m > 0.0) || !std::isfinite(propeller_radius_m)) {
    return "propeller_radius_m: must be a positive finite number, got " + std::to_string(propeller_radius_m);
  }
  if (!(thrust_arrow_length > 0.0) || !std::isfinite(thrust_arrow_length)) {
    return "thrust_arrow_length: must be a positive finite number, got " + std::to_string(thrust_arrow_length);
  }
  return {};
}

VehicleLayout vehicle_layout(const Configuration& c, const RenderOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) throw InputError(why);
  const Camera cam = Camera::for_view(options.view);
  OverlapOptions oo;
  oo.propeller_radius_m = options.propeller_radius_m;
  const Painter P = build_vehicle(c, options, cam, rotor_overlaps(c, oo));
  return layout_for(P.bounds(), options, cam);
}

RenderResult render_vehicle(const Configuration& c, const RenderOptions& options, const std::string& path) {
  if (const std::string why = options.validate(); !why.empty()) throw InputError(why);
  RenderResult res;
  res.path = path;
  res.format = image_format_for_path(path);
  res.view = options.view;
  const Camera cam = Camera::for_view(options.view);
  OverlapOptions oo;
  oo.propeller_radius_m = options.propeller_radius_m;
  res.overlaps = rotor_overlaps(c, oo);
  const Painter P = build_vehicle(c, options, cam, res.overlaps);
  res.layout = layout_for(P.bounds(), options, cam);
  write_image(path, res.layout.width_px, res.layout.height_px, options.palette.background, [&](Canvas& cv) {
    P.paint(cv, res.layout.viewport);
    if (options.decorations) draw_decorations(cv, c, options, res.layout, res.overlaps);
  });
  return res;
}

}  // namespace dodeca::render
