// The results a chain of the anytime search may continue, each at most once.
#include "continuation_pool.hpp"

#include <algorithm>
#include <cmath>

#include "moves.hpp"

namespace dodeca::optimize::annealing {

ContinuationPool::Entry* ContinuationPool::find(const std::vector<ModuleSpec>& key) {
  for (auto& e : entries_)
    if (e.modules == key) return &e;
  return nullptr;
}

void ContinuationPool::add(const std::vector<ModuleSpec>& m, double merit) {
  std::vector<ModuleSpec> key = normalised(m);
  if (find(key)) return;
  if (entries_.size() < kContinuePoolCapacity) {
    entries_.push_back({std::move(key), merit, false});
    return;
  }
  auto worst = std::min_element(entries_.begin(), entries_.end(),
                                [](const Entry& a, const Entry& b) { return a.merit < b.merit; });
  if (worst->merit < merit) *worst = {std::move(key), merit, false};
}

void ContinuationPool::add_continued(double from_merit, const std::vector<ModuleSpec>& m, double merit) {
  if (merit < from_merit + kContinueMinGain * std::abs(from_merit)) return;
  add(m, merit);
}

void ContinuationPool::improve(const std::vector<ModuleSpec>& before, const std::vector<ModuleSpec>& after,
                               double merit) {
  if (Entry* e = find(normalised(before))) {
    e->modules = normalised(after);
    e->merit = merit;
    return;
  }
  add(after, merit);
}

std::optional<std::size_t> ContinuationPool::take(double best_merit) {
  // Merits are signed (minimised objectives are negated), so "within" is measured on |best|.
  const double floor = best_merit - kContinueWithin * std::abs(best_merit);
  std::optional<std::size_t> pick;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    if (e.continued || e.merit < floor) continue;
    if (!pick || e.merit > entries_[*pick].merit) pick = i;
  }
  if (pick) entries_[*pick].continued = true;
  return pick;
}

}  // namespace dodeca::optimize::annealing
