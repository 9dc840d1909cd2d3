#pragma once
/// @file The cut generator of the mixed-integer model: tangent cuts of the second-order cones of
/// Program V.1 (site cones ‖d_s‖ ≤ ū − u_min, ‖d_s‖ ≤ u_max − ū and, with the perspective
/// formulation, the option cones) and of the structural cone ‖ŵ‖ ≤ 1 (eq. 44, scaled). Every cut
/// is a tangent plane of a convex cone, so globally valid. Internal (see model.hpp).

#include <CglCutGenerator.hpp>
#include <OsiCuts.hpp>

#include <chrono>

#include "model.hpp"

namespace dodeca::optimize::mip {

using Clock = std::chrono::steady_clock;

/// Largest cone violation of a solution vector (relative to u_max − u_min), site and option cones.
[[nodiscard]] double cone_violation(const Layout& L, const double* x, double u_min, double u_max);

/// Tangent cuts for the cones of Program V.1 and the structural cone, as a Cgl generator (Cbc
/// calls generateCuts at every node) and directly (generate_at).
class ConeCuts : public CglCutGenerator {
 public:
  /// `tol`: violation (relative to u_max − u_min) cut off at integral points; `fractional_tol`:
  /// the (looser) one at LP points with a fractional binary, where cuts only tighten the bound.
  ConeCuts(const Layout& L, double u_min, double u_max, double tol, double fractional_tol = 0.0,
           Clock::time_point deadline = Clock::time_point::max());
  void generateCuts(const OsiSolverInterface& si, OsiCuts& cs, const CglTreeInfo info = CglTreeInfo()) override;
  /// Tangent cuts of every cone violated at the point x (column values): the structural cone,
  /// the site cones ‖d_s‖ ≤ ū − u_min, ‖d_s‖ ≤ u_max − ū and, with `perspective`, the option cones
  /// ‖q_{s,k}‖ ≤ w_{s,k} − u_min b_{s,k}, ‖q_{s,k}‖ ≤ u_max b_{s,k} − w_{s,k}.
  void generate_at(const double* x, OsiCuts& cs, bool integral = true);
  /// The cuts generateCuts adds at the LP point x: with the integral tolerance `tol` when every
  /// binary is integral (to kIntegralityTolerance), otherwise with `fractional_tol`.
  void cuts_at(const double* x, OsiCuts& cs);
  CglCutGenerator* clone() const override { return new ConeCuts(*this); }
  [[nodiscard]] int added() const { return added_; }
  /// After this time generateCuts adds nothing (which ends Cbc's cut loop).
  void set_deadline(Clock::time_point deadline) { deadline_ = deadline; }
  /// CoinWallclockTime() at the deadline (0: none), given to Clp before every LP after a cut pass.
  double wall_deadline = 0.0;

 private:
  /// Tangent cuts aᵀŵ ≤ ‖a‖ of the structural cone ‖ŵ‖ ≤ 1 (eq. 44, scaled), see cone_cuts.cpp.
  void structural_cut(const double* x, bool integral, OsiCuts& cs);
  /// Cuts g·v + terms[side] ≤ rhs[side] for the sides whose cone ‖v‖ ≤ margin[side] is
  /// violated by more than tol·scale (g = v/‖v‖).
  void tangent(const Vector3& v, std::array<double, 2> margin, std::array<int, 3> cols, const Terms& lower_side,
               const Terms& upper_side, std::array<double, 2> rhs, double scale, OsiCuts& cs);
  Layout L_;
  double u_min_, u_max_, tol_, fractional_tol_;
  Clock::time_point deadline_;
  int added_ = 0;
};

}  // namespace dodeca::optimize::mip
