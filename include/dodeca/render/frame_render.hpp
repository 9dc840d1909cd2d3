#pragma once
/// @file Pictures of deformed frames (figs. 12 and 13) with cairo, from the structure library's
/// frame and fields: members coloured red in
/// compression and blue in tension, colour intensity proportional to |axial load|, the unloaded
/// frame in light grey, applied forces as arrows. PNG or SVG by file extension.

#include <string>

#include "dodeca/structure/frame_export.hpp"

namespace dodeca::render {

/// View and styling of `render_frame`.
struct FrameRenderOptions {
  int width_px = 900;
  int height_px = 700;
  /// Orthographic view: camera azimuth (about +z, from +x) and elevation above the x–y plane.
  double azimuth_deg = -60.0;
  double elevation_deg = 25.0;
  /// Displacements are scaled so that the largest one is drawn as this fraction of the frame size.
  double deformation_fraction = 0.08;
  bool show_undeformed = true;
  bool show_forces = true;
  /// Colour the members by axial load (when given); otherwise dark grey.
  bool colour_by_axial_load = true;
  std::string title;
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Draws the frame with `fields` (displacement, axial_load, force may each be empty) to `path`
/// (".png" or ".svg"). @throws InputError for an unknown extension, invalid options or a file that
/// cannot be written.
void render_frame(const std::string& path, const structure::Frame& frame, const structure::FrameFields& fields,
                  const FrameRenderOptions& options = {});

}  // namespace dodeca::render
