#pragma once
/// @file Pictures of configurations: module frames, rotor discs, thrust directions (docs/render.md).
///
/// Each module is drawn as its dodecahedron frame D + p_i (a rotated module has the same frame,
/// since its orientation is a symmetry of D), its rotor disc (rotor_overlap.hpp) coloured by spin,
/// and an arrow along the thrust direction η_i. Depth is resolved with the painter's algorithm;
/// frame edges on the far side of their module are drawn lighter. The top view hatches rotor-disc
/// overlaps (fig. 17). Pictures carry a title, a legend and a scale bar in metres.

#include <string>
#include <vector>

#include "dodeca/config/configuration.hpp"
#include "dodeca/render/cairo_backend.hpp"
#include "dodeca/render/camera.hpp"
#include "dodeca/render/painter.hpp"
#include "dodeca/render/rotor_overlap.hpp"

namespace dodeca::render {

/// Colours of the pictures (docs/render.md).
struct Palette {
  Rgba cw = Rgba::hex(0x2B6CB0);          ///< CW rotors (blue)
  Rgba ccw = Rgba::hex(0xDD6B20);         ///< CCW rotors (orange)
  Rgba frame = Rgba::hex(0x2D3748);       ///< near frame edges
  Rgba frame_back = Rgba::hex(0xA0AEC0);  ///< far frame edges (lighter)
  Rgba thrust = Rgba::hex(0x276749);      ///< thrust arrows (green)
  Rgba overlap = Rgba::hex(0xC53030);     ///< rotor-disc overlap hatch (red)
  Rgba text = Rgba::hex(0x1A202C);
  Rgba muted_text = Rgba::hex(0x4A5568);
  Rgba background = Rgba::hex(0xFFFFFF);
  double disc_alpha = 0.28;               ///< opacity of rotor-disc fills (overlaps look darker)
};

/// Options of `render_vehicle`.
struct RenderOptions {
  View view = View::kIso;
  int width_px = 900;      ///< picture width; the height follows from the vehicle's extent
  bool labels = true;      ///< module indices
  bool decorations = true; ///< title, legend and scale bar
  std::string title;       ///< empty: the configuration name
  double propeller_radius_m = kPropellerRadiusM;
  /// Length of a thrust arrow from the module centre, inradius units (circumradius 1.258).
  double thrust_arrow_length = 1.55;
  Palette palette;
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Where the vehicle lands in the picture (for tests and callers that annotate pictures).
struct VehicleLayout {
  Camera camera = Camera::for_view(View::kIso);
  Viewport viewport;
  int width_px = 0;
  int height_px = 0;
  /// Pixel (x right, y down) of body-frame point `p_B` (inradius units).
  [[nodiscard]] Vector2 to_pixel(const Vector3& p_B) const { return viewport.to_px(camera.project(p_B)); }
};

/// What `render_vehicle` wrote.
struct RenderResult {
  std::string path;
  ImageFormat format = ImageFormat::kSvg;
  View view = View::kIso;
  VehicleLayout layout;
  /// Top-view rotor-disc overlaps (the same for every view; hatched in the top view).
  std::vector<RotorOverlap> overlaps;
};

/// The layout `render_vehicle` uses for `c` and `options`. @throws InputError for invalid options.
[[nodiscard]] VehicleLayout vehicle_layout(const Configuration& c, const RenderOptions& options);

/// Draws `c` and writes an SVG or PNG file chosen by the extension of `path`.
/// @throws InputError for invalid options, an extension other than .svg/.png (case-insensitive)
/// or a file that cannot be written.
RenderResult render_vehicle(const Configuration& c, const RenderOptions& options, const std::string& path);

}  // namespace dodeca::render
