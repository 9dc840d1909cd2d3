#pragma once
/// @file The model of a candidate (a list of ModuleSpec), built without a Configuration: its
/// allocation problem, the uniform hover input and the hover power, shared by the scoring, the
/// constraints' violation measure, the hover deflection and the re-check. Internal.

#include <algorithm>
#include <vector>

#include "dodeca/allocation/problem.hpp"
#include "dodeca/config/configuration.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/tolerances.hpp"
#include "dodeca/types.hpp"

namespace dodeca::optimize::detail {

/// The allocation problem of a candidate: M_tt of Fact II.6 (centred), the hover wrench t^h of
/// its weight, the input box; u^h left to `prepare` (minimum norm) unless set by the caller.
allocation::AllocationProblem candidate_problem(const std::vector<ModuleSpec>& modules, const ModuleParams& params);

/// The uniform hover input u^h = ū·1 with ū from the vertical balance, and the wrench residual
/// ‖M_tt(ū·1) − t^h‖ (N) it leaves; without upward thrust `u` is empty and the residual is the weight.
struct UniformHover {
  VectorX u;
  double residual = 0.0;
  [[nodiscard]] bool exact(const Wrench& t_h) const {
    return u.size() > 0 && residual <= tol::kLpFeasibility * std::max(t_h.norm(), 1.0);
  }
};

UniformHover uniform_hover(const allocation::AllocationProblem& ap);

/// Hover power Σ_i (u_i)^{3/2} (Section III.B.3, inputs below 0 counted as 0) in units of one rotor
/// at u = 1: the power objective.
double hover_power(const VectorX& u);

}  // namespace dodeca::optimize::detail
