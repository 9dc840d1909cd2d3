#pragma once
/// @file Data and pictures of Figs. 8–10 (Section III.C): the s-sweep of C_s (Program III.3 with
/// Q_s), the power curve with the M_tt⁺ and Program III.4 lines, and the reachable sets T_C and T
/// projected on the thrust and torque spaces (convex hulls with qhull).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/allocation/hull.hpp"
#include "dodeca/allocation/programs.hpp"
#include "dodeca/allocation/zonotope.hpp"

namespace dodeca::allocation {

struct SweepOptions {
  int points = 41;               ///< s values, log-spaced over [s_min, s_max] (Fig. 8: 0.01 … 100)
  double s_min = 0.01;
  double s_max = 100.0;
  std::vector<double> set_s = {0.1, 1.0, 10.0};  ///< C_s whose reachable sets are drawn (Fig. 10)
  ProgramOptions program;
  std::optional<Matrix6> sigma;  ///< Σ for the power curve; default default_command_covariance
  /// Largest n for which T's projections are built from all 2^n box corners.
  int max_corner_modules = 18;
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// One s of the sweep.
struct SweepPoint {
  double s = 0.0;
  Authority authority;           ///< closed-form authority of C_s (Fig. 8)
  double max_avg_power = 0.0;    ///< eq. (15) max over modules (Fig. 9)
  double radius = 0.0;           ///< Q_s ellipse radius of C_s
  SolveStatus status = SolveStatus::kFailure;
};

/// A reachable set projected on the thrust (3-D) and torque (3-D) spaces: points and hulls.
struct ReachableProjection {
  std::string label;             ///< "C_s, s = 0.1" … or "T (global)"
  Eigen::MatrixXd thrust_points; ///< 3 × V (N), relative to t^h
  Eigen::MatrixXd torque_points; ///< 3 × V (N m), relative to t^h
  Hull thrust_hull, torque_hull;
  bool valid = false;            ///< false if the projection is lower-dimensional (hull skipped)
};

struct SweepData {
  std::vector<SweepPoint> points;
  double pinv_power = 0.0;       ///< dotted line of Fig. 9
  double power_optimal_power = 0.0;  ///< dashed line of Fig. 9 (Program III.4)
  SolveStatus power_status = SolveStatus::kFailure;
  Authority pinv_authority;
  GlobalAuthority global;        ///< exact authority of T
  std::vector<ReachableProjection> sets;  ///< C_s for set_s, then T (Fig. 10)
};

/// Computes the data of Figs. 8–10. @throws InputError for invalid options.
[[nodiscard]] SweepData allocation_sweep(const PreparedProblem& p, const SweepOptions& options = {});

/// Writes fig8_authority.csv, fig9_power.csv, fig10_sets.json and sweep.json into `dir` (created);
/// render::write_sweep_pictures (render/sweep_plots.hpp) draws the figures from the same data.
/// @throws InputError if the folder cannot be written.
void write_sweep(const SweepData& data, const std::filesystem::path& dir);

}  // namespace dodeca::allocation
