#pragma once
/// @file Pictures of Figs. 8–10 with cairo from the allocation sweep: log-x line plots and 3-D
/// polytope projections.
#include <filesystem>
#include <string>
#include <vector>

#include "dodeca/allocation/sweep.hpp"

namespace dodeca::render {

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
                   const std::vector<allocation::ReachableProjection>& sets);

/// The pictures of a sweep in `dir`: fig8_authority.{svg,png} (authority of C_s per subspace),
/// fig9_power.{svg,png} (power against Program III.4 and the pseudo-inverse) and
/// fig10_reachable.{svg,png}. @throws InputError if a file cannot be written.
void write_sweep_pictures(const allocation::SweepData& d, const std::filesystem::path& dir, const std::string& title);

}  // namespace dodeca::render
