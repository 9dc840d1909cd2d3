// Rigid-body integrator (eqs. 7-9) against closed forms and conserved quantities.

#include <gtest/gtest.h>

#include <cmath>

#include "dodeca/config/module_params.hpp"
#include "dodeca/sim/rigid_body.hpp"

namespace dodeca::sim {
namespace {

/// A hand-made plant: 4 rotors up on a square of half-side 0.3 m, alternating spins.
PlantModel square_plant() {
  PlantModel p;
  p.mass_kg = 6.8;
  p.inertia_kgm2 << 0.40, 0.01, 0.0, 0.01, 0.50, 0.02, 0.0, 0.02, 0.80;
  p.M_tt.resize(6, 4);
  const double k_th = 55.6, k_to = 0.89, a = 0.3;
  const double px[4] = {a, -a, -a, a}, py[4] = {a, a, -a, -a}, eps[4] = {1, -1, 1, -1};
  for (int i = 0; i < 4; ++i) {
    const Vector3 eta(0, 0, 1), pos(px[i], py[i], 0);
    p.M_tt.col(i) << k_th * eta, k_to * eps[i] * eta + k_th * pos.cross(eta);
  }
  return p;
}

TEST(RigidBody, FreeFallIsExactForRk4) {
  RigidBodyIntegrator body(square_plant(), 0.05);
  RigidBodyState s;
  s.u = VectorX::Zero(4);
  s.v = Vector3(1.0, -2.0, 3.0);
  const double dt = 0.001;
  const int steps = 2000;
  for (int k = 0; k < steps; ++k) body.step(s, VectorX::Zero(4), ExternalLoads{}, dt);
  const double t = steps * dt;
  // x(t) = v0 t − ½ g t² e_z: a quadratic, integrated exactly by RK4 (round-off only).
  EXPECT_NEAR(s.x.x(), 1.0 * t, 1e-10);
  EXPECT_NEAR(s.x.y(), -2.0 * t, 1e-10);
  EXPECT_NEAR(s.x.z(), 3.0 * t - 0.5 * kGravity * t * t, 1e-9);
}

TEST(RigidBody, TorqueFreeMotionConservesEnergyAndAngularMomentum) {
  const PlantModel p = square_plant();
  RigidBodyIntegrator body(p, 0.05);
  RigidBodyState s;
  s.u = VectorX::Zero(4);
  s.omega = Vector3(2.0, -1.0, 0.5);  // tumbling about no principal axis
  const Matrix3& J = p.inertia_kgm2;
  const double E0 = 0.5 * s.omega.dot(J * s.omega);
  const Vector3 L0 = s.q * (J * s.omega);  // inertial angular momentum
  for (int k = 0; k < 10000; ++k) body.step(s, VectorX::Zero(4), ExternalLoads{}, 0.001);
  const double E1 = 0.5 * s.omega.dot(J * s.omega);
  const Vector3 L1 = s.q * (J * s.omega);
  // RK4 local error O(dt⁵): over 10 s at 1 kHz the drift is ~1e-10 relative.
  EXPECT_NEAR(E1 / E0, 1.0, 1e-8);
  EXPECT_LT((L1 - L0).norm() / L0.norm(), 1e-8);
  EXPECT_NEAR(s.q.norm(), 1.0, 1e-14);
}

TEST(RigidBody, MotorLagFollowsTheExponential) {
  const double tau = 0.05;
  RigidBodyIntegrator body(square_plant(), tau);
  RigidBodyState s;
  s.u = VectorX::Zero(4);
  VectorX cmd = VectorX::Constant(4, 0.6);
  cmd(3) = 1.7;  // beyond u_max: saturated to 1
  for (int k = 0; k < 100; ++k) body.step(s, cmd, ExternalLoads{}, 0.001);
  const double f = 1.0 - std::exp(-0.1 / tau);
  // RK4 on u' = (c − u)/τ with h/τ = 0.02: global error ≈ (h/τ)⁴/120 per time constant ≈ 1e-9.
  EXPECT_NEAR(s.u(0), 0.6 * f, 2e-9);
  EXPECT_NEAR(s.u(3), 1.0 * f, 2e-9);
}

TEST(RigidBody, HoverInputIsAnEquilibrium) {
  const PlantModel p = square_plant();
  RigidBodyIntegrator body(p, 0.05);
  Wrench t_h = Wrench::Zero();
  t_h(kFz) = p.mass_kg * kGravity;
  const VectorX u_h = p.M_tt.completeOrthogonalDecomposition().solve(t_h);
  RigidBodyState s;
  s.u = u_h;
  for (int k = 0; k < 5000; ++k) body.step(s, u_h, ExternalLoads{}, 0.001);
  EXPECT_LT(s.x.norm(), 1e-9);
  EXPECT_LT(s.omega.norm(), 1e-12);
}

TEST(RigidBody, ConstantTorqueAboutAPrincipalAxis) {
  PlantModel p = square_plant();
  p.inertia_kgm2 = Eigen::Vector3d(0.4, 0.5, 0.8).asDiagonal();
  RigidBodyIntegrator body(p, 0.05);
  RigidBodyState s;
  s.u = VectorX::Zero(4);
  ExternalLoads loads;
  loads.torque_B = Vector3(0, 0, 0.2);
  loads.force_I = Vector3(0, 0, p.mass_kg * kGravity);  // cancel gravity
  for (int k = 0; k < 1000; ++k) body.step(s, VectorX::Zero(4), loads, 0.001);
  // ψ = ½ (τ/J) t² about z.
  const double psi = 2.0 * std::atan2(s.q.z(), s.q.w());
  EXPECT_NEAR(psi, 0.5 * 0.2 / 0.8 * 1.0, 1e-9);
}

TEST(RigidBody, BadPlantIsRejectedWithTheField) {
  PlantModel p = square_plant();
  p.mass_kg = 0.0;
  try {
    RigidBodyIntegrator body(p, 0.05);
    FAIL() << "expected InputError";
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "plant.mass_kg: must be finite and > 0, got 0.000000");
  }
  try {
    RigidBodyIntegrator body(square_plant(), -1.0);
    FAIL() << "expected InputError";
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "motor_time_constant_s: must be finite and > 0, got -1.000000");
  }
}

}  // namespace
}  // namespace dodeca::sim
