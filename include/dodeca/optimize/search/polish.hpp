#pragma once
/// @file The deterministic polish at the end of the search (search.hpp). Internal.

#include <vector>

#include "dodeca/optimize/search/chain.hpp"

namespace dodeca::optimize::annealing {

/// Steepest ascent over every single move (rotor, spin, relocation, branch shift) of `cur`,
/// repeated while it improves by more than a relative 1e-9, within a budget of
/// `options.iterations` candidates and the time limit. Updates `cur`, `cur_s` and, on an
/// improvement, `time_to_best`.
void polish(SearchContext& ctx, std::vector<ModuleSpec>& cur, Score& cur_s, double& time_to_best);

}  // namespace dodeca::optimize::annealing
