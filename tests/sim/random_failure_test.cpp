// A rotor that fails at a random time, on every built-in: the simulator must keep flying exactly
// when an independent static analysis says the remaining rotors can hover, and otherwise say
// "cannot keep flying". The prediction does not come from the simulator: it is the allocation
// library's failure analysis (exact hover test t^h ∈ T', a hover input strictly inside the box)
// plus an SVD check that the remaining range contains the wrench directions the controller needs.

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>
#include <string>

#include "dodeca/allocation/failures.hpp"
#include "dodeca/allocation/problem.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/sim/allocation_bridge.hpp"
#include "dodeca/sim/simulator.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::sim {
namespace {

/// Failures drawn per built-in (rotor and time), from a fixed seed so that a failure is reproducible.
constexpr int kDrawsPerBuiltin = 3;
constexpr unsigned kSeed = 20261218;
/// The failure happens somewhere in [kEarliest, kLatest] s; the run goes on kAfter s beyond it, long
/// enough for the slow default position loop (about 0.4 rad/s laterally) to settle again: the worst
/// case, tetra-deca losing rotor 4, rolls 3.6 deg during the detection delay, drifts 0.77 m and is
/// back within the settling tolerance about 25 s later.
constexpr double kEarliest = 0.1;
constexpr double kLatest = 4.0;
constexpr double kAfter = 30.0;
/// A survivor stays within this distance (m) of its set point through the failure transient.
constexpr double kMaxDeviation = 1.0;

int svd_rank(const Eigen::MatrixXd& A) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const Eigen::VectorXd s = svd.singularValues();
  if (s.size() == 0 || s(0) == 0.0) return 0;
  int r = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) r += s(i) > tol::kRankRelative * s(0) ? 1 : 0;
  return r;
}

/// The range of M' contains every direction the controller must produce: all six when M' still has
/// rank 6, else f_z and the three torques (the under-actuated controller tilts for f_x, f_y).
bool range_has_needed_directions(const Eigen::MatrixXd& M, int dof) {
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(6, dof >= 6 ? 6 : 4);
  if (dof >= 6) {
    E.setIdentity();
  } else {
    for (int k = 0; k < 4; ++k) E(2 + k, k) = 1.0;
  }
  Eigen::MatrixXd ME(6, M.cols() + E.cols());
  ME << M, E;
  return svd_rank(ME) == svd_rank(M);
}

TEST(RandomFailure, EveryBuiltinKeepsFlyingExactlyWhenTheRemainingRotorsCanHover) {
  std::mt19937 rng(kSeed);
  int survivors = 0, grounded = 0;
  for (const auto& b : builtin_list()) {
    const Configuration c = builtin(b.name);
    const int n = static_cast<int>(c.size());
    allocation::FailureOptions fo;
    fo.pairs = false;
    const std::vector<allocation::FailureCase> cases =
        allocation::rotor_failures(allocation::prepare(allocation::make_problem(c)), fo);
    ASSERT_EQ(static_cast<int>(cases.size()), n) << b.name;
    const PlantModel plant = plant_from_configuration(c);
    std::uniform_int_distribution<int> pick_rotor(0, n - 1);
    std::uniform_real_distribution<double> pick_time(kEarliest, kLatest);
    for (int draw = 0; draw < kDrawsPerBuiltin; ++draw) {
      const int rotor = pick_rotor(rng);
      const double t_fail = pick_time(rng);
      const allocation::FailureCase& fc = cases[static_cast<std::size_t>(rotor)];
      ASSERT_EQ(fc.failed, std::vector<int>{rotor});
      Eigen::MatrixXd M = plant.M_tt;
      M.col(rotor).setZero();
      const bool predicted = fc.reoptimised && range_has_needed_directions(M, fc.dof);

      SimOptions o;
      o.scenario = Scenario::kFailure;
      o.failed_rotor = rotor;
      o.step_time_s = t_fail;
      o.duration_s = t_fail + kAfter;
      const SimResult r = simulate(plant, o);
      const std::string what = b.name + " rotor " + std::to_string(rotor) + " at t = " + std::to_string(t_fail) +
                               " s: " + r.message;
      ASSERT_EQ(r.failed_rotors, std::vector<int>{rotor}) << what;
      if (predicted) {
        ++survivors;
        EXPECT_TRUE(r.metrics.stable) << what;
        EXPECT_TRUE(r.reallocated) << what;
        EXPECT_LT(r.metrics.max_position_error_m, kMaxDeviation) << what;
        EXPECT_EQ(r.message.find("cannot keep flying"), std::string::npos) << what;
      } else {
        ++grounded;
        EXPECT_FALSE(r.metrics.stable) << what;
        EXPECT_FALSE(r.reallocated) << what;
        EXPECT_NE(r.message.find("cannot keep flying"), std::string::npos) << what;
      }
    }
  }
  // Both outcomes occur among the built-ins (the fact the flight documentation states: four
  // over-actuated vehicles survive, the others cannot continue).
  EXPECT_GT(survivors, 0);
  EXPECT_GT(grounded, 0);
}

}  // namespace
}  // namespace dodeca::sim
