#pragma once
/// @file The deterministic polish of the search (search.hpp): it ends every cooling of a chain and
/// the search itself. Internal.

#include <vector>

#include "chain.hpp"

namespace dodeca::optimize::annealing {

/// Candidates in one neighbourhood scan of the polish at `cur` (an upper bound: branch shifts
/// that collide are counted too). It mirrors the scan's loops but builds no candidate (each
/// would be a copy of the vehicle, and a branch shift also a connectivity test).
[[nodiscard]] long long neighbourhood_size(const SearchContext& ctx, const std::vector<ModuleSpec>& cur);

/// Steepest ascent over every single move (rotor, spin, relocation, branch shift) of `cur`,
/// repeated while it improves by more than a relative 1e-9, within a budget of
/// `options.iterations` candidates and until `deadline` seconds of the search (0: the time limit;
/// negative: none) or cancellation. Updates `cur`, `cur_s` and, on an improvement,
/// `time_to_best`. Returns true when it ended at a local optimum (not cut by budget or time).
bool polish(SearchContext& ctx, std::vector<ModuleSpec>& cur, Score& cur_s, double& time_to_best,
            double deadline = 0.0);

}  // namespace dodeca::optimize::annealing
