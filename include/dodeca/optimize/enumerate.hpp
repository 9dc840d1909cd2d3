#pragma once
/// @file Exhaustive enumeration of valid configurations for small n (validation of the MIP and
/// of the search).
///
/// Positions are enumerated as lattice animals (lattice_animals.hpp) up to translation, optionally
/// also up to the 120° rotation about z. Rotors range over
/// the allowed directions (default the 10 upward ones of H) and spins over {CW, CCW}ⁿ.
/// Symmetry reduction: the group of geometry::vertical_symmetries() (C_3, the rotations by 0°, 120°
/// and 240° about z: the maps of the lattice that also map H to itself and fix +z) maps the input
/// box to itself and rotates t-space orthogonally, so every scalar objective is invariant and one
/// animal per orbit suffices. A global spin flip is NOT a symmetry in general (it changes the
/// drag-torque term only; the group has no mirror that could compensate), so spins are enumerated
/// fully; `fix_first_spin` exists for objectives that do not depend on spin.

#include <optional>
#include <vector>

#include "dodeca/optimize/lattice_animals.hpp"
#include "dodeca/optimize/scoring.hpp"

namespace dodeca::optimize {

/// True when one animal per 120°-rotation orbit represents every candidate under `constraints`:
/// the allowed rotor set maps to itself under the rotation and no minimum authority is set along
/// x or y (which the rotation mixes). H, the lattice, the objectives, wake, layers, hover and the
/// hover deflection are invariant.
[[nodiscard]] bool rotation_reduction_exact(const Constraints& constraints, const std::vector<int>& allowed);

struct EnumerationOptions {
  int modules = 4;
  Objective objective = Objective::kTorque;
  Constraints constraints;
  ScoreOptions score;
  /// Fixed positions (all occupied) instead of all animals.
  std::optional<std::vector<LatticePoint>> positions;
  /// One animal per 120°-rotation orbit (ignored with `positions`, and not applied when the
  /// constraints are not rotation invariant: allowed rotors not mapped to themselves, or a minimum
  /// authority along x or y).
  bool reduce_rotation = true;
  bool fix_first_spin = false;   ///< module 0 spins CW (only valid for spin-independent objectives)
  long long max_candidates = 50'000'000;  ///< refuse larger enumerations
  [[nodiscard]] std::string validate() const;
};

struct EnumerationResult {
  long long animals = 0;
  bool rotation_reduced = false;  ///< one animal per rotation orbit was enumerated
  long long candidates = 0;      ///< (positions, rotors, spins) triples examined
  long long feasible = 0;        ///< candidates satisfying every constraint
  bool found = false;
  std::vector<ModuleSpec> best;
  Score score;
  double seconds = 0.0;
};

/// Enumerates every candidate and returns the best. @throws InputError for invalid options or
/// when the enumeration exceeds max_candidates.
[[nodiscard]] EnumerationResult enumerate(const EnumerationOptions& options, const ModuleParams& params = {});

}  // namespace dodeca::optimize
