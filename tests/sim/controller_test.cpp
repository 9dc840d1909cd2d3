// Allocator and automatic gains: closed-form checks and independent recomputations.

#include <gtest/gtest.h>

#include <cmath>

#include "dodeca/allocation/problem.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/sim/controller.hpp"

namespace dodeca::sim {
namespace {

Wrench hover_wrench_of(const PlantModel& p) {
  Wrench t = Wrench::Zero();
  t(kFz) = p.mass_kg * kGravity;
  return t;
}

TEST(Allocator, UnsaturatedCommandIsThePseudoInverse) {
  const PlantModel p = plant_from_configuration(builtin("hexarotor"));
  const Wrench t_h = hover_wrench_of(p);
  auto a = make_pinv_allocator(p.M_tt, t_h, p.u_min, p.u_max);
  Wrench t = t_h;
  t(kFz) *= 1.05;
  t(kTx) = 0.3;
  t(kTy) = -0.2;
  t(kTz) = 0.05;
  VectorX u(p.rotors());
  const AllocationFlags f = a->allocate(t, u);
  EXPECT_FALSE(f.saturated);
  EXPECT_LT((u - dynamics::pseudo_inverse(p.M_tt) * t).norm(), 1e-12);
  EXPECT_LT((p.M_tt * u - t).norm(), 1e-9);
}

TEST(Allocator, SaturationScalesTorquesAndKeepsThrust) {
  const PlantModel p = plant_from_configuration(builtin("quadrotor"));
  const Wrench t_h = hover_wrench_of(p);
  auto a = make_pinv_allocator(p.M_tt, t_h, p.u_min, p.u_max);
  Wrench t = t_h;
  t(kTz) = 50.0;  // far beyond the yaw authority
  VectorX u(p.rotors());
  const AllocationFlags f = a->allocate(t, u);
  EXPECT_TRUE(f.saturated);
  EXPECT_GT(f.torque_scale, 0.0);
  EXPECT_LT(f.torque_scale, 1.0);
  EXPECT_GE(u.minCoeff(), p.u_min);
  EXPECT_LE(u.maxCoeff(), p.u_max);
  const Wrench got = p.M_tt * u;
  EXPECT_NEAR(got(kFz), t_h(kFz), 1e-9);                     // thrust priority
  EXPECT_NEAR(got(kTz), f.torque_scale * t(kTz), 1e-9);      // same direction, scaled
  EXPECT_NEAR(std::min(u.minCoeff() - p.u_min, p.u_max - u.maxCoeff()), 0.0, 1e-12);  // on the boundary
}

TEST(Allocator, AxisAuthorityIsTheLargestFeasibleExcursion) {
  for (const char* name : {"quadrotor", "tetra-quad", "hexarotor-6dof"}) {
    const PlantModel p = plant_from_configuration(builtin(name));
    auto a = make_pinv_allocator(p.M_tt, hover_wrench_of(p), p.u_min, p.u_max);
    for (int axis = kTx; axis <= kTz; ++axis) {
      const double A = axis_authority(*a, axis, p.u_min, p.u_max);
      ASSERT_GT(A, 0.0);
      auto inside = [&](double s) {
        const VectorX u = a->hover_input() + a->matrix().col(axis) * s;
        return u.minCoeff() >= p.u_min - 1e-12 && u.maxCoeff() <= p.u_max + 1e-12;
      };
      EXPECT_TRUE(inside(A) && inside(-A)) << name << " axis " << axis;
      EXPECT_FALSE(inside(1.001 * A) && inside(-1.001 * A)) << name << " axis " << axis;
    }
  }
}

TEST(Allocator, FeasibleHoverAfterFailureSatisfiesEquationAndBounds) {
  const PlantModel p = plant_from_configuration(builtin("array-4x4"));
  ActuationMatrix M = p.M_tt;
  M.col(0).setZero();
  VectorX u;
  ASSERT_TRUE(find_feasible_hover(M, hover_wrench_of(p), p.u_min, p.u_max, u));
  EXPECT_LT((M * u - hover_wrench_of(p)).cwiseAbs().maxCoeff(), 1e-6);
  const HoverSearchOptions opt;
  EXPECT_GE(u.minCoeff(), p.u_min + opt.margin_fraction * (p.u_max - p.u_min) - 1e-12);
  EXPECT_LE(u.maxCoeff(), p.u_max);
}

TEST(Allocator, HoverMarginAgreesWithTheAllocationLibrarysLp) {
  // Independent route: the allocation library's centred-hover LP (Ipopt) maximises the same
  // common margin that find_feasible_hover brackets by bisection + Dykstra projections.
  for (const char* name : {"array-4x4", "tetra-deca", "omni-12"}) {
    const PlantModel p = plant_from_configuration(builtin(name));
    ActuationMatrix M = p.M_tt;
    M.col(1).setZero();
    VectorX u;
    ASSERT_TRUE(find_feasible_hover(M, hover_wrench_of(p), p.u_min, p.u_max, u)) << name;
    // The failed rotor's entry is free; compare the margin over the working rotors.
    double mine = 1e9;
    for (Eigen::Index i = 0; i < u.size(); ++i)
      if (i != 1) mine = std::min(mine, std::min(p.u_max - u(i), u(i) - p.u_min));
    ActuationMatrix M_rest(6, p.rotors() - 1);
    for (int i = 0, k = 0; i < p.rotors(); ++i)
      if (i != 1) M_rest.col(k++) = p.M_tt.col(i);
    const allocation::CentredHover lp = allocation::centred_hover_input(M_rest, hover_wrench_of(p), p.u_min, p.u_max);
    ASSERT_EQ(lp.status, SolveStatus::kOptimal) << name;
    // The LP optimum bounds ours from above; ours is within the bisection resolution (0.48/2^12)
    // plus the trials near the optimum that Dykstra's sweep cap rejects: 1e-3 of the input range.
    EXPECT_LE(mine, lp.margin + 1e-6) << name;
    EXPECT_GE(mine, lp.margin - 1e-3) << name;
  }
}

TEST(Allocator, StandardHexarotorHasNoInteriorHoverAfterARotorFailure) {
  // Known property of the alternating-spin hexarotor: after losing one rotor the opposite one
  // must stop to balance yaw, so no hover input keeps every rotor strictly inside its range.
  const PlantModel p = plant_from_configuration(builtin("hexarotor"));
  ActuationMatrix M = p.M_tt;
  M.col(0).setZero();
  VectorX u;
  EXPECT_FALSE(find_feasible_hover(M, hover_wrench_of(p), p.u_min, p.u_max, u));
  // The allocation library's LP agrees: the best common margin of the 5 working rotors is 0.
  ActuationMatrix M_rest = p.M_tt.rightCols(p.rotors() - 1);
  const allocation::CentredHover lp = allocation::centred_hover_input(M_rest, hover_wrench_of(p), p.u_min, p.u_max);
  EXPECT_LT(lp.margin, 1e-6);
}

TEST(Gains, AttitudeLoopsAreStableAndWellDampedForEveryBuiltin) {
  /// Minimum damping ratio of the attitude/rate design (rate pole factor 1/3, separation 4: the
  /// design's weakest pair has ζ ≈ 0.58; authority-limited axes are slower and better damped).
  constexpr double kMinDamping = 0.55;
  for (const auto& b : builtin_list()) {
    const PlantModel p = plant_from_configuration(builtin(b.name));
    auto a = make_pinv_allocator(p.M_tt, hover_wrench_of(p), p.u_min, p.u_max);
    const ControllerGains g = tune_gains(p, *a, ControlMode::kUnderactuated, kDefaultMotorTimeConstant);
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::VectorXcd poles =
          attitude_axis_poles(g.k_att(axis), g.k_rate(axis), g.ki_rate(axis), kDefaultMotorTimeConstant);
      for (Eigen::Index i = 0; i < poles.size(); ++i) {
        EXPECT_LT(poles(i).real(), 0.0) << b.name << " axis " << axis;
        EXPECT_GE(-poles(i).real() / std::abs(poles(i)), kMinDamping) << b.name << " axis " << axis;
      }
    }
  }
}

TEST(Gains, RateLoopPolesAreThePlacedOnes) {
  // Independent check of the coefficient matching: the closed rate loop s³ + s²/τ + (k/τ)s + ki/τ
  // must have the double pole ω and the pole 1/τ − 2ω.
  const PlantModel p = plant_from_configuration(builtin("tetra-quad"));
  auto a = make_pinv_allocator(p.M_tt, hover_wrench_of(p), p.u_min, p.u_max);
  const double tau = kDefaultMotorTimeConstant;
  const ControllerGains g = tune_gains(p, *a, ControlMode::kUnderactuated, tau);
  for (int axis = 0; axis < 3; ++axis) {
    const double w = g.rate_bandwidth(axis), q = 1.0 / tau - 2.0 * w;
    auto poly = [&](double s) { return s * s * s + s * s / tau + g.k_rate(axis) / tau * s + g.ki_rate(axis) / tau; };
    auto dpoly = [&](double s) { return 3 * s * s + 2 * s / tau + g.k_rate(axis) / tau; };
    EXPECT_NEAR(poly(-w), 0.0, 1e-9 * w * w * w);
    EXPECT_NEAR(dpoly(-w), 0.0, 1e-9 * w * w);  // double root
    EXPECT_NEAR(poly(-q), 0.0, 1e-9 * q * q * q);
  }
}

TEST(Gains, AuthorityRuleScalesWeakAxesSameRuleEverywhere) {
  const TuningOptions opt;
  for (const auto& b : builtin_list()) {
    const PlantModel p = plant_from_configuration(builtin(b.name));
    auto a = make_pinv_allocator(p.M_tt, hover_wrench_of(p), p.u_min, p.u_max);
    const ControllerGains g = tune_gains(p, *a, ControlMode::kUnderactuated, kDefaultMotorTimeConstant, opt);
    for (int axis = 0; axis < 3; ++axis) {
      const double demand = p.inertia_kgm2(axis, axis) * g.k_rate(axis) * g.k_att(axis) * opt.nominal_attitude_error_rad;
      const double limit = opt.authority_fraction * g.torque_authority(axis);
      EXPECT_LE(demand, limit * (1 + 1e-9)) << b.name << " axis " << axis;
      if (g.torque_limited[static_cast<std::size_t>(axis)]) EXPECT_NEAR(demand, limit, 1e-6 * limit);
      else EXPECT_NEAR(g.rate_bandwidth(axis), opt.rate_pole_factor / kDefaultMotorTimeConstant, 1e-12);
    }
  }
  // The tetra-quad's yaw (eq. 45: the top motor carries 3x the yaw coefficient) is the weakest.
  const PlantModel tq = plant_from_configuration(builtin("tetra-quad"));
  const PlantModel q4 = plant_from_configuration(builtin("quadrotor"));
  auto at = make_pinv_allocator(tq.M_tt, hover_wrench_of(tq), tq.u_min, tq.u_max);
  auto aq = make_pinv_allocator(q4.M_tt, hover_wrench_of(q4), q4.u_min, q4.u_max);
  EXPECT_LT(axis_authority(*at, kTz, 0, 1), 0.5 * axis_authority(*aq, kTz, 0, 1));
}

TEST(Gains, InvalidOptionsNameTheField) {
  const PlantModel p = plant_from_configuration(builtin("quadrotor"));
  auto a = make_pinv_allocator(p.M_tt, hover_wrench_of(p), p.u_min, p.u_max);
  TuningOptions opt;
  opt.authority_fraction = 2.0;
  try {
    (void)tune_gains(p, *a, ControlMode::kUnderactuated, 0.05, opt);
    FAIL() << "expected InputError";
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "tuning.authority_fraction: must be in (0, 1], got 2.000000");
  }
}

}  // namespace
}  // namespace dodeca::sim
