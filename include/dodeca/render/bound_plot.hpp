#pragma once
/// @file The course of a certification: its proven bound and its incumbent over time (the
/// `bound_history` of `dodeca optimize --method certify`), with the gap between them shaded.
#include <string>
#include <vector>

namespace dodeca::render {

/// One point of the history; a value that is not known yet is NaN.
struct BoundPoint {
  double seconds = 0.0, incumbent = 0.0, bound = 0.0;
};

struct BoundPlotOptions {
  int width_px = 720, height_px = 360;
  std::string title;
  std::string value_label = "Torque authority (N m)";
};

/// Writes the plot to `path` (".png" or ".svg"): the bound falls and the incumbent rises in steps.
/// @throws InputError for an empty history, a non-increasing time, a size below 200 px, another
/// extension or a file that cannot be written.
void write_bound_plot(const std::vector<BoundPoint>& history, const std::string& path, const BoundPlotOptions& opt = {});

}  // namespace dodeca::render
