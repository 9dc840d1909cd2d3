#pragma once
/// @file The root cut loop of the mixed-integer model, run before Cbc: the outer approximation
/// of the cones refined at the root LP's point until it converges. Internal (see model.hpp).

#include <OsiClpSolverInterface.hpp>

#include <functional>

#include "cone_cuts.hpp"

namespace dodeca::optimize::mip {

/// What the loop did. `bound` is the smallest value of a proven-optimal LP of the loop (a valid
/// upper bound on r: every row added is a tangent plane of a convex cone, so the LP stays a
/// relaxation); kInf when no pass finished.
struct RootCutLoop {
  int passes = 0;          ///< LPs re-solved to optimality after adding cuts
  int cuts = 0;            ///< rows added
  bool converged = false;  ///< no cone violated beyond the generator's tolerance at the last point
  bool lp_failed = false;  ///< a re-solve ended without a proven optimum (time, numerics)
  double bound = kInf;
  double longest_pass_seconds = 0.0;  ///< the slowest re-solve (Cbc's budget keeps one in reserve)
};

/// Refines the optimal root LP in `solver`: at its point the tangent cuts of `cuts` (fractional
/// tolerance at fractional points) are added as rows and the LP is re-solved, for at most
/// `max_passes` passes, until no cut is found, a re-solve fails, `deadline` passes or `stop()`
/// returns true. `report(bound)` is called after each pass.
[[nodiscard]] RootCutLoop refine_root(OsiClpSolverInterface& solver, ConeCuts& cuts, int max_passes,
                                      Clock::time_point deadline, const std::function<bool()>& stop,
                                      const std::function<void(double)>& report);

}  // namespace dodeca::optimize::mip
