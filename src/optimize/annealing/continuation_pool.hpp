#pragma once
/// @file Which result a chain of the anytime search continues (search.hpp, rounds). Internal:
/// used by src/optimize/ and its tests.

#include <optional>
#include <vector>

#include "dodeca/optimize/search.hpp"

namespace dodeca::optimize::annealing {

/// A result is continued only if it lies at most this share of |best merit| below the best: the first continuations that reached the best known 12-module value started at
/// 0.92–0.955 of it (bench/HISTORY.md), results further down are other basins' leftovers.
constexpr double kContinueWithin = 0.08;
/// A continuation's result is a new result (continued in turn) only if it improves on the one it
/// continued by this share of |merit|; otherwise the one continued is exhausted.
constexpr double kContinueMinGain = 0.002;
/// Results held at most (memory stays bounded over long runs; a 12-module round adds two and a
/// 60 s run has about 20 rounds): when full, the worst gives way to a better one.
constexpr std::size_t kContinuePoolCapacity = 256;

/// The distinct results of a search's chains, each continued (re-heated restarts from it) at most
/// once. Measured at 12 modules: the first continuation of a good result reaches the best known
/// value in 5 of 37 chains (14 %), a fresh start in about 7 %, and continuing a result that a chain
/// already failed to improve in 0 of 35 (bench/HISTORY.md); so a continuation slot takes the best
/// result not yet continued rather than the incumbent again.
class ContinuationPool {
 public:
  /// Adds a chain's result (normalised, so a translate of a held configuration is not added; when
  /// kContinuePoolCapacity results are held, it replaces the worst if better).
  void add(const std::vector<ModuleSpec>& m, double merit);
  /// Adds the result of a chain that continued a result of merit `from_merit`, if it improved on
  /// it by kContinueMinGain (the one continued is already marked so by take()).
  void add_continued(double from_merit, const std::vector<ModuleSpec>& m, double merit);
  /// Replaces the entry holding `before` by `after` (e.g. the incumbent once polished), keeping
  /// whether it was continued; adds `after` if `before` is not held.
  void improve(const std::vector<ModuleSpec>& before, const std::vector<ModuleSpec>& after, double merit);
  /// The best entry not yet continued whose merit is within kContinueWithin of `best_merit`,
  /// marked continued; nothing if there is none (the slot then starts fresh). The index is valid
  /// until the next add.
  [[nodiscard]] std::optional<std::size_t> take(double best_merit);
  [[nodiscard]] const std::vector<ModuleSpec>& config(std::size_t i) const { return entries_.at(i).modules; }
  [[nodiscard]] double merit(std::size_t i) const { return entries_.at(i).merit; }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    std::vector<ModuleSpec> modules;  ///< normalised (annealing::normalised)
    double merit = 0.0;
    bool continued = false;
  };
  /// The entry holding the normalised configuration `key`, or null.
  Entry* find(const std::vector<ModuleSpec>& key);
  std::vector<Entry> entries_;
};

}  // namespace dodeca::optimize::annealing
