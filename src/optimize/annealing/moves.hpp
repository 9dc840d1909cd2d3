#pragma once
/// @file The moves of the annealing search (search.hpp): each keeps a configuration a connected
/// set of distinct lattice points. Internal: used by src/optimize/ and its tests.

#include <optional>
#include <random>
#include <vector>

#include "dodeca/optimize/search.hpp"

namespace dodeca::optimize::annealing {

/// Deterministic helpers on mt19937_64 (its raw output is specified by the standard, unlike the
/// distributions), so results do not depend on the standard library.
struct Rng {
  explicit Rng(unsigned long long seed) : g(seed) {}
  std::mt19937_64 g;
  std::size_t below(std::size_t k) { return static_cast<std::size_t>(g() % k); }
  double unit() { return static_cast<double>(g() >> 11) * 0x1.0p-53; }
};

/// True when the modules other than `skip` are connected.
[[nodiscard]] bool connected_without(const std::vector<ModuleSpec>& m, std::size_t skip);

/// Free lattice sites adjacent to the modules other than `skip`, without skip's own site: where
/// module `skip` can be relocated (sorted and distinct, so the draw from it is reproducible).
[[nodiscard]] std::vector<LatticePoint> relocation_sites(const std::vector<ModuleSpec>& m, std::size_t skip);

/// A proposed move: the candidate state, and the element whose rotor and spin are to be refitted
/// (chosen as the best of every allowed rotor and spin at its new site), or −1; `known`: the
/// checks the candidate passes whenever `cur` is feasible (rotor, spin and swap moves keep the
/// shape and every wake but those of the modules whose rotor changed).
struct Move {
  std::vector<ModuleSpec> candidate;
  int refit = -1;
  KnownChecks known;
};

/// Branch shift: the part of the vehicle hanging at module i off its neighbour j (the component
/// of i once j is removed; or the rest, whichever is smaller), as a mask over the modules. An arm
/// of a tree-like vehicle gets longer, shorter or turns in one step, keeping the rotor pattern
/// that made it good; single-module relocations would have to pass through many poor
/// intermediate states for the same change.
[[nodiscard]] std::vector<char> branch_of(const std::vector<ModuleSpec>& c, std::size_t i, std::size_t j);

/// The modules of `moved` shifted by d; false if they overlap the rest or the result is
/// disconnected.
bool shift(std::vector<ModuleSpec>& c, const std::vector<char>& moved, const LatticePoint& d);

/// Neighbours of module i in the vehicle (ascending).
[[nodiscard]] std::vector<std::size_t> neighbours_of(const std::vector<ModuleSpec>& c, std::size_t i);

/// A random branch shift (module, neighbour, offset drawn uniformly); false if it fails.
bool shift_branch(std::vector<ModuleSpec>& c, Rng& rng);

/// A random move of `cur` (3/9 relocate with refit, 3/9 rotor, 1/9 spin, 1/9 swap, 1/9 branch
/// shift), or nothing when the drawn move does not apply.
[[nodiscard]] std::optional<Move> propose(const std::vector<ModuleSpec>& cur, const std::vector<int>& allowed, Rng& rng);

/// `m` translated so that its first module is at the origin.
[[nodiscard]] std::vector<ModuleSpec> normalised(std::vector<ModuleSpec> m);

}  // namespace dodeca::optimize::annealing
