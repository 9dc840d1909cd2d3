#include "dodeca/render/frame_render.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

#include "dodeca/render/plot.hpp"
#include "dodeca/status.hpp"

namespace dodeca::render {

using structure::Frame;
using structure::FrameFields;

namespace {

/// Margin around the drawing, fraction of the picture size.
constexpr double kMargin = 0.08;
/// Colour of unloaded members / of the undeformed frame (RGB).
constexpr double kIdle = 0.78;
constexpr double kGhost = 0.86;
/// Arrow length of the largest applied force, fraction of the frame size; forces below
/// kSmallForce of the largest get no arrow; arrow heads are kArrowHead line widths long.
constexpr double kArrowFraction = 0.18;
constexpr double kSmallForce = 0.05;
constexpr double kArrowHead = 3.0;
/// Line width (fraction of the smaller side), title size (fraction of the height, least px).
constexpr double kLineFraction = 0.004;
constexpr double kTitleFraction = 0.025;
constexpr double kMinTitlePx = 10.0;
/// Least extent (m) of a drawn frame, so a single joint still gets a finite scale.
constexpr double kMinExtent = 1e-12;
/// Depths of the undeformed frame (behind everything) and of arrows and title (in front).
constexpr double kBehind = -std::numeric_limits<double>::max();
constexpr double kInFront = std::numeric_limits<double>::max();

/// Member colour: red in compression, blue in tension, intensity ∝ |N| / N_max; dark grey when
/// not coloured by load.
Rgba member_colour(bool by_load, double N, double nmax) {
  if (!by_load) return Rgba{0.25, 0.25, 0.25};
  const double t = std::abs(N) / nmax;
  if (N < 0.0) return Rgba{kIdle + t * (0.85 - kIdle), kIdle * (1 - t), kIdle * (1 - t)};
  return Rgba{kIdle * (1 - t), kIdle * (1 - t), kIdle + t * (0.85 - kIdle)};
}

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

namespace {

/// Checks the sizes of `fields` against the frame and the extension of `path`.
void check_input(const std::string& path, const Frame& frame, const FrameFields& fields) {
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
}

/// The joints undeformed (X) and deformed (Y, displacements scaled to deformation_fraction of the
/// frame size), the view and the projection that fits both into the picture.
struct Scene {
  std::vector<Vector3> X, Y;
  double size = 0.0;  ///< frame diagonal (m)
  double dmax = 0.0;  ///< largest displacement (m)
  Vector3 view;       ///< towards the camera
  Projector P;
};

Scene make_scene(const Frame& frame, const FrameFields& fields, const FrameRenderOptions& o) {
  Scene sc;
  const int nj = frame.num_joints();
  constexpr double deg = std::numbers::pi / 180.0;
  const double az = o.azimuth_deg * deg, el = o.elevation_deg * deg;
  sc.view = Vector3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  Projector& P = sc.P;
  P.right = Vector3::UnitZ().cross(sc.view).normalized();
  P.up = sc.view.cross(P.right);
  P.w = o.width_px;
  P.h = o.height_px;
  sc.X.resize(static_cast<std::size_t>(nj));
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (int j = 0; j < nj; ++j) {
    sc.X[static_cast<std::size_t>(j)] = joint_m(frame, j);
    lo = lo.cwiseMin(sc.X[static_cast<std::size_t>(j)]);
    hi = hi.cwiseMax(sc.X[static_cast<std::size_t>(j)]);
  }
  sc.size = std::max((hi - lo).norm(), kMinExtent);
  if (fields.displacement.size() != 0) sc.dmax = fields.displacement.colwise().norm().maxCoeff();
  const double amp = sc.dmax > 0.0 ? o.deformation_fraction * sc.size / sc.dmax : 0.0;
  sc.Y = sc.X;
  for (int j = 0; j < nj && sc.dmax > 0.0; ++j) sc.Y[static_cast<std::size_t>(j)] += amp * fields.displacement.col(j);
  Bounds b;
  for (const auto* pts : {&sc.X, &sc.Y})
    for (const auto& p : *pts) b.extend(Vector2(p.dot(P.right), p.dot(P.up)));
  P.cx = 0.5 * (b.min.x() + b.max.x());
  P.cy = 0.5 * (b.min.y() + b.max.y());
  P.scale = (1 - 2 * kMargin) * std::min(P.w / std::max(b.width(), kMinExtent), P.h / std::max(b.height(), kMinExtent));
  return sc;
}

}  // namespace

void render_frame(const std::string& path, const Frame& frame, const FrameFields& fields,
                  const FrameRenderOptions& o) {
  if (auto why = o.validate(); !why.empty()) throw InputError(why);
  check_input(path, frame, fields);
  const int nj = frame.num_joints();
  const int nm = frame.num_members();
  const Scene sc = make_scene(frame, fields, o);
  const Projector& P = sc.P;
  const std::vector<Vector3>&X = sc.X, &Y = sc.Y;
  const double size = sc.size, dmax = sc.dmax;
  const Vector3& view = sc.view;
  Figure fig(o.width_px, o.height_px);
  const double lw = std::max(1.0, kLineFraction * std::min(P.w, P.h));
  auto at = [&](const Vector3& p) {
    const auto q = P(p);
    return Vector2(q[0], q[1]);
  };
  if (o.show_undeformed && dmax > 0.0) {
    const Stroke ghost{Rgba{kGhost, kGhost, kGhost}, lw, 0.0};
    for (const auto& m : frame.members)
      fig.polyline({at(X[static_cast<std::size_t>(m[0])]), at(X[static_cast<std::size_t>(m[1])])}, ghost, kBehind);
  }
  // Members at their depth along the view direction (the painter paints back to front).
  const bool coloured = o.colour_by_axial_load && fields.axial_load.size() == nm && nm > 0;
  const double nmax = coloured ? fields.axial_load.cwiseAbs().maxCoeff() : 0.0;
  for (int i = 0; i < nm; ++i) {
    const auto& m = frame.members[static_cast<std::size_t>(i)];
    const Vector3& a = Y[static_cast<std::size_t>(m[0])];
    const Vector3& b = Y[static_cast<std::size_t>(m[1])];
    fig.polyline({at(a), at(b)}, Stroke{member_colour(coloured && nmax > 0.0, coloured ? fields.axial_load[i] : 0.0, nmax), 2.0 * lw, 0.0},
                 (a + b).dot(view));
  }
  if (o.show_forces && fields.force.size() != 0) {
    const double fmax = fields.force.colwise().norm().maxCoeff();
    const Stroke green{Rgba{0.1, 0.55, 0.1}, lw, 0.0};
    for (int j = 0; j < nj && fmax > 0.0; ++j) {
      const Vector3 f = fields.force.col(j);
      if (f.norm() < kSmallForce * fmax) continue;
      const Vector3 tip = Y[static_cast<std::size_t>(j)] + kArrowFraction * size * f / fmax;
      fig.arrow(at(Y[static_cast<std::size_t>(j)]), at(tip), green, kArrowHead * lw, kInFront);
    }
  }
  if (!o.title.empty()) {
    TextStyle ts;
    ts.size_px = std::max(kMinTitlePx, kTitleFraction * P.h);
    ts.anchor = TextAnchor::kLeft;
    fig.text(0.02 * P.w, 0.05 * P.h, o.title, ts, kInFront);
  }
  try {
    fig.write(path);
  } catch (const InputError&) {
    throw InputError("render: cannot write '" + path + "'");
  }
}

}  // namespace dodeca::render
