#pragma once
/// @file Exact authority of the global reachable set T (Definition III.3), beyond the paper.
///
/// T = {M_tt u | u_min ≤ u ≤ u_max} is a zonotope: centre c = M_tt 1 (u_min + u_max)/2 and
/// generators g_i = M_tt e_i (u_max − u_min)/2. Inside range(M_tt) (dimension r, coordinates Kᵀ t)
/// every facet is parallel to r − 1 linearly independent generators, so its normal ν is orthogonal
/// to them and the facet pair lies at ±(νᵀc + Σ_i |νᵀ g_i|). The largest ball of a subspace S ⊂
/// range(M_tt) around t^h inside T therefore has radius
///   min over those ν of (Σ_i |νᵀ g_i| − |νᵀ (t^h − c)|) / ‖S K ν‖,
/// an exact finite computation over the C(n, r − 1) generator subsets (parallel generators merged).
/// This is the authority of ideal real-time allocation; the ratio to the authority of a fixed C
/// (authority.hpp) says what the matrix method gives up.
///
/// Any unit direction ν gives an upper bound (Σ_i |νᵀ g_i| − |νᵀ(t^h − c)|)/‖S K ν‖ on each radius
/// (the ball must fit between the two supporting hyperplanes of T normal to ν), and T contains T_C
/// for every proper C, so the authority of the pseudo-inverse is a lower bound: a run stopped by
/// its time budget returns this certified bracket.

#include <cstdint>
#include <functional>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/cancel.hpp"
#include "dodeca/status.hpp"

namespace dodeca::allocation {

/// Options of global_authority.
struct ZonotopeOptions {
  /// Refuse (status kLimit, nothing computed) when C(n', r − 1) exceeds this (n' = generators
  /// after merging). C(100, 5) = 75 287 520 fits.
  std::uint64_t max_subsets = 2'000'000'000;
  /// Stop after this many seconds of enumeration and return the certified bracket with status
  /// kLimit (0 = no budget).
  double max_seconds = 0.0;
  /// Worker threads (0 = std::thread::hardware_concurrency()). The result does not depend on it.
  int threads = 0;
  /// Called from the calling thread about every 0.2 s with (subsets examined, total); may be empty.
  std::function<void(std::uint64_t, std::uint64_t)> progress;
  /// Requested (e.g. by Ctrl-C): stop as at the time budget, certified bracket, status kInterrupted.
  CancelToken cancel;
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Exact authority of T per subspace (Fig. 8 subspaces), plus the sphere radius.
struct GlobalAuthority {
  /// Largest ball of each subspace inside T (0 if not in range(M_tt)). When status is kLimit
  /// after a partial enumeration: the certified lower bound (the pseudo-inverse's authority).
  Authority authority;
  /// Largest ball of range(M_tt) around t^h inside T (lower bound when stopped, as `authority`).
  double sphere_radius = 0.0;
  /// Certified upper bounds: the minimum over the facet normals examined (= authority and
  /// sphere_radius when the enumeration is complete).
  Authority upper;
  double sphere_upper = 0.0;
  std::uint64_t subsets = 0;  ///< (r − 1)-generator subsets examined (candidate facet normals)
  std::uint64_t total_subsets = 0;  ///< C(n', r − 1)
  std::uint64_t facets = 0;   ///< candidate normals that were facet normals (each ±ν counted once)
  SolveStatus status = SolveStatus::kOptimal;  ///< kLimit if max_subsets or max_seconds was exceeded, kInterrupted if cancelled, kInfeasible if t^h ∉ T (beyond tol::kLpFeasibility relative)
  std::string message;
  double seconds = 0.0;

  /// A run stopped early (time budget or cancel) after examining some subsets: `authority` and
  /// `upper` are then a certified bracket worth reporting.
  [[nodiscard]] bool is_bracket() const noexcept {
    return (status == SolveStatus::kLimit || status == SolveStatus::kInterrupted) && subsets > 0;
  }
  /// Exact, or a certified bracket: something to report.
  [[nodiscard]] bool usable() const noexcept { return status == SolveStatus::kOptimal || is_bracket(); }
};

/// Exact global authority (see the file comment). The (r − 1)-subsets are grouped by their first
/// r − 2 generators: one orthonormal basis of the plane orthogonal to those serves every
/// completion, whose normal is then the perpendicular of the last generator's projection on that
/// plane, and Σ_i |νᵀ g_i| is a sum over the 2-D projections; the groups are shared among threads.
/// Never throws for a prepared problem. @throws InputError for invalid options.
[[nodiscard]] GlobalAuthority global_authority(const PreparedProblem& p, const ZonotopeOptions& options = {});

/// The same result by the direct route (one SVD per generator subset, single thread): the test
/// oracle of global_authority. Honours max_subsets only.
[[nodiscard]] GlobalAuthority global_authority_by_subsets(const PreparedProblem& p,
                                                          const ZonotopeOptions& options = {});

}  // namespace dodeca::allocation
