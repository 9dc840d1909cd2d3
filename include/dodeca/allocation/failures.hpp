#pragma once
/// @file Rotor failures: DOF, hover feasibility and re-optimised authority (beyond the paper).
///
/// A failed rotor keeps its module (mass, t^h unchanged) but produces nothing: its column of M_tt
/// is removed and its input is 0. For every single failure (and every pair when n ≥ 8):
///   - DOF = rank of the remaining actuation matrix;
///   - hover feasibility, exactly: t^h ∈ T' (zonotope test of zonotope.hpp);
///   - the allocation re-optimised by Program III.2 around a hover input strictly inside the box
///     (u^h = M'⁺ t^h if strictly inside, else the most centred hover input, centred_hover_input),
///     with its closed-form authority, and the exact global authority of T'.

#include <vector>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/allocation/programs.hpp"

namespace dodeca::allocation {

struct FailureOptions {
  bool pairs = true;           ///< also every pair of failures when n ≥ kPairsFromModules
  ProgramOptions program;      ///< for the re-optimisation
};
/// Pairs of failures are analysed from this many modules on (n ≥ 8; smaller vehicles get single
/// failures only).
inline constexpr int kPairsFromModules = 8;

/// Outcome of one failure case.
struct FailureCase {
  std::vector<int> failed;       ///< module indices of the failed rotors
  int dof = 0;                   ///< rank of the remaining actuation matrix
  bool hover_feasible = false;   ///< t^h ∈ T' (exact)
  bool reoptimised = false;      ///< Program III.2 was solved (hover input strictly inside the box)
  double sphere_radius = 0.0;    ///< Program III.2 radius after re-optimisation (0 if not hoverable)
  Authority authority;           ///< closed-form authority of the re-optimised C (all 0 if not)
  double global_sphere_radius = 0.0;  ///< largest ball in T' ∩ range (exact)
  SolveStatus status = SolveStatus::kOptimal;  ///< of the re-optimisation
  std::string message;
};

/// Every single failure, then (if enabled and n ≥ 8) every pair, in lexicographic order.
[[nodiscard]] std::vector<FailureCase> rotor_failures(const PreparedProblem& p, const FailureOptions& o = {});

}  // namespace dodeca::allocation
