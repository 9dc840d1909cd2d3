#pragma once
// Shared helpers of the allocation tests: hand-made actuation matrices independent of the
// configuration module (so results can be checked on vehicles that are not in the repo).
#include <Eigen/Dense>
#include <random>

#include "dodeca/allocation/lawson.hpp"
#include "dodeca/allocation/problem.hpp"

namespace dodeca::allocation::testing {

/// A synthetic 6DOF vehicle: n rotors at random positions in a ball of radius 0.5 m with random
/// unit thrust directions biased upwards, k_th = 10 N, k_to/k_th = 0.016 m, alternating spins,
/// hover at mass `hover_fraction` of the total upward thrust. Deterministic for a given seed.
inline AllocationProblem synthetic_problem(int n, unsigned seed, double hover_fraction = 0.35) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  ActuationMatrix M(6, n);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d eta(0.6 * nd(gen), 0.6 * nd(gen), 1.0 + 0.2 * nd(gen));
    eta.normalize();
    const Eigen::Vector3d p(0.5 * nd(gen), 0.5 * nd(gen), 0.2 * nd(gen));
    const double eps = (i % 2 == 0) ? 1.0 : -1.0;
    M.col(i).head<3>() = 10.0 * eta;
    M.col(i).tail<3>() = 10.0 * (0.016 * eps * eta + p.cross(eta));
  }
  AllocationProblem pr;
  pr.M_tt = M;
  pr.t_h.setZero();
  pr.t_h(2) = hover_fraction * M.row(2).sum();
  // Make t^h exactly reachable by moving the centre of the torques: use t^h = M_tt u0, u0 = const.
  pr.t_h = M * Eigen::VectorXd::Constant(n, hover_fraction);
  pr.u_min = 0.0;
  pr.u_max = 1.0;
  return pr;
}

/// Relative gap of a tight Lawson solve in the tests: two such solves agree to about 1e-7.
inline constexpr double kTightGap = 1e-9;

/// Lawson options converged to kTightGap, with iterations enough for the late, slow ones.
inline LawsonOptions tight_lawson() {
  LawsonOptions o;
  o.tolerance = kTightGap;
  o.max_iterations = 200000;
  return o;
}

}  // namespace dodeca::allocation::testing
