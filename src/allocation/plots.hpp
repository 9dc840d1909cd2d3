#pragma once
/// @file (internal) Cairo pictures of Figs. 8–10: log-x line plots and 3-D polytope projections.
#include <filesystem>
#include <string>
#include <vector>

#include "dodeca/allocation/sweep.hpp"

namespace dodeca::allocation::detail {

struct Series {
  std::string name;
  std::vector<double> x, y;
};
struct HLine {
  std::string name;
  double y = 0.0;
  int dash = 1;  ///< 1 dashed, 2 dotted
};

/// Log-x line plot; writes `<base>.svg` and `<base>.png`.
void line_plot(const std::filesystem::path& base, const std::string& title, const std::string& xlabel,
               const std::string& ylabel, const std::vector<Series>& series, const std::vector<HLine>& hlines);

/// Grid of reachable-set projections: one row per set, thrust (left) and torque (right), identical
/// scales per column; writes `<base>.svg` and `<base>.png`.
void polytope_grid(const std::filesystem::path& base, const std::string& title,
                   const std::vector<ReachableProjection>& sets);

}  // namespace dodeca::allocation::detail
