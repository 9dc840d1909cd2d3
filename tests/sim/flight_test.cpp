// Closed-loop scenarios: the documented flight-performance checks and the paper's Table II / Section VI.B facts.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "dodeca/config/builtins.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/sim/allocation_bridge.hpp"
#include "dodeca/sim/simulator.hpp"

namespace dodeca::sim {
namespace {

SimResult run(const std::string& name, Scenario sc, double duration, SimOptions o = {}) {
  o.scenario = sc;
  o.duration_s = duration;
  return simulate(plant_from_configuration(builtin(name)), o);
}

class HoverEveryBuiltin : public ::testing::TestWithParam<std::string> {};

TEST_P(HoverEveryBuiltin, StableForSixtySecondsWithAutomaticGains) {
  const PlantModel p = plant_from_configuration(builtin(GetParam()));
  SimOptions o;
  o.duration_s = 60.0;
  o.noise.enabled = true;  // the estimator-free controller must tolerate sensor noise
  const SimResult r = simulate(p, o);
  ASSERT_TRUE(r.metrics.stable) << r.message;
  EXPECT_LT(r.metrics.max_position_error_m, 0.05);
  EXPECT_LT(r.metrics.max_attitude_error_deg, 1.0);
  EXPECT_EQ(r.metrics.saturated_fraction, 0.0);
  // The mean hover input equals the static one (minimum-norm hover input of M_tt), to the
  // small bias noise and control leave.
  EXPECT_NEAR(r.metrics.mean_motor_input, r.hover_input_pinv_mean, 2e-3);
  EXPECT_EQ(r.samples.size(), 60u * 100u + 1u);
}

INSTANTIATE_TEST_SUITE_P(Builtins, HoverEveryBuiltin,
                         ::testing::Values("quadrotor", "hexarotor", "hexarotor-6dof", "tetra-quad", "tetra-deca",
                                           "tetra-hexadeca", "array-4x4", "omni-12"),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (char& c : s)
                             if (c == '-') c = '_';
                           return s;
                         });

TEST(TableII, HoverInputsOfPlanarAndSixDofVehicles) {
  // Table II: quadrotor 0.30, hexarotor 0.31, 6DOF hexarotor 0.58. The model has no wake loss
  // for one-layer vehicles, so these are m g / (n k_th) (and the 6DOF tilt penalty); the paper's
  // values are rounded flight averages: ±0.015 covers rounding plus the hexarotor's
  // measured 0.31.
  EXPECT_NEAR(run("quadrotor", Scenario::kHover, 10).metrics.mean_motor_input, 0.30, 0.015);
  EXPECT_NEAR(run("hexarotor", Scenario::kHover, 10).metrics.mean_motor_input, 0.31, 0.015);
  EXPECT_NEAR(run("hexarotor-6dof", Scenario::kHover, 10).metrics.mean_motor_input, 0.58, 0.015);
}

TEST(TableII, WakeModelMakesTetrahedraNeedMoreInput) {
  // Section VI.C: overlapped configurations need more input to hover (0.34-0.37 vs 0.30).
  SimOptions o;
  o.wake.enabled = true;
  for (const char* name : {"tetra-quad", "tetra-deca", "tetra-hexadeca"}) {
    const SimResult r = run(name, Scenario::kHover, 30, o);
    ASSERT_TRUE(r.metrics.stable) << name << ": " << r.message;
    EXPECT_GT(r.metrics.mean_motor_input, 0.31) << name;
    EXPECT_LT(r.metrics.mean_motor_input, 0.40) << name;
  }
  EXPECT_NEAR(run("quadrotor", Scenario::kHover, 10, o).metrics.mean_motor_input, 0.30, 0.005);
}

TEST(YawStep, TetraQuadYawIsVisiblyWeakerThanQuadrotor) {
  // Section VI.B / eq. (45): the tetra-quad's yaw authority is low.
  const SimResult q = run("quadrotor", Scenario::kYawStep, 20);
  const SimResult t = run("tetra-quad", Scenario::kYawStep, 20);
  ASSERT_TRUE(q.metrics.stable && t.metrics.stable);
  EXPECT_LT(t.gains.torque_authority(2), 0.5 * q.gains.torque_authority(2));
  // The automatic gains scale the yaw loop down to the authority: a slower heading change.
  EXPECT_GT(t.metrics.rise_time_s, 1.2 * q.metrics.rise_time_s);
  EXPECT_GT(t.metrics.settling_time_s, 1.2 * q.metrics.settling_time_s);
  EXPECT_LT(t.gains.rate_bandwidth(2), q.gains.rate_bandwidth(2));
  // Both reach the new heading.
  EXPECT_GE(q.metrics.settling_time_s, 0.0);
  EXPECT_GE(t.metrics.settling_time_s, 0.0);
}

TEST(YawDisturbance, TetraQuadDeviatesMoreUnderTheSameYawTorque) {
  SimOptions o;
  o.disturbance.torque_B = Vector3(0.0, 0.0, 0.15);  // N m, below both authorities
  const SimResult q = run("quadrotor", Scenario::kHover, 15, o);
  const SimResult t = run("tetra-quad", Scenario::kHover, 15, o);
  ASSERT_TRUE(q.metrics.stable && t.metrics.stable);
  EXPECT_GT(t.metrics.max_yaw_error_deg, 1.5 * q.metrics.max_yaw_error_deg);
}

TEST(Translate, SixDofVehiclesTranslateOneMetreWithoutTilting) {
  for (const char* name : {"hexarotor-6dof", "omni-12"}) {
    const SimResult r = run(name, Scenario::kTranslate, 30);  // authority-limited gains: the torque-optimised omni-12 moves slowly
    ASSERT_TRUE(r.metrics.stable) << name << ": " << r.message;
    EXPECT_EQ(r.mode, ControlMode::kFullyActuated);
    EXPECT_LT(r.metrics.max_attitude_error_deg, 1.0) << name;
    EXPECT_LT(r.metrics.max_tilt_deg, 1.0) << name;
    EXPECT_NEAR(r.samples.back().x.x(), 1.0, 0.02) << name;
    EXPECT_GE(r.metrics.settling_time_s, 0.0) << name;
  }
}

TEST(Translate, UnderactuatedVehiclesMustTiltToTranslate) {
  const SimResult r = run("quadrotor", Scenario::kTranslate, 20);
  ASSERT_TRUE(r.metrics.stable) << r.message;
  EXPECT_GT(r.metrics.max_tilt_deg, 0.1);
  EXPECT_NEAR(r.samples.back().x.x(), 1.0, 0.05);
}

TEST(NominalManoeuvres, NoSaturationSmallOvershootForEveryBuiltin) {
  for (const auto& b : builtin_list()) {
    for (Scenario sc : {Scenario::kStep, Scenario::kTranslate}) {
      const SimResult r = run(b.name, sc, 20);
      ASSERT_TRUE(r.metrics.stable) << b.name << " " << to_string(sc) << ": " << r.message;
      EXPECT_EQ(r.metrics.saturated_fraction, 0.0) << b.name << " " << to_string(sc);
      EXPECT_LT(r.metrics.overshoot_percent, 5.0) << b.name << " " << to_string(sc);
      EXPECT_GE(r.metrics.settling_time_s, 0.0) << b.name << " " << to_string(sc);
      EXPECT_LT(r.metrics.max_position_error_m, 0.1) << b.name << " " << to_string(sc);
    }
  }
}

TEST(Failure, OveractuatedVehiclesSurviveASingleRotorFailure) {
  for (const char* name : {"array-4x4", "tetra-hexadeca", "tetra-deca"}) {
    for (int rotor : {0, 1}) {
      SimOptions o;
      o.failed_rotor = rotor;
      const SimResult r = run(name, Scenario::kFailure, 15, o);
      EXPECT_TRUE(r.metrics.stable) << name << " rotor " << rotor << ": " << r.message;
      EXPECT_TRUE(r.reallocated);
      ASSERT_EQ(r.failed_rotors.size(), 1u);
      EXPECT_EQ(r.failed_rotors[0], rotor);
      EXPECT_LT(r.metrics.max_position_error_m, 0.2);
      // The remaining rotors carry the weight: the mean input rises by n / (n − 1).
      const int n = static_cast<int>(r.metrics.mean_input_per_rotor.size());
      EXPECT_NEAR(r.metrics.mean_motor_input, r.hover_input_pinv_mean * n / (n - 1), 0.01);
    }
  }
}

TEST(Failure, VehiclesWithoutRedundancyReportThatTheyCannotKeepFlying) {
  for (const char* name : {"quadrotor", "tetra-quad", "hexarotor"}) {
    const SimResult r = run(name, Scenario::kFailure, 5);
    EXPECT_FALSE(r.metrics.stable) << name;
    EXPECT_NE(r.message.find("cannot keep flying"), std::string::npos) << name << ": " << r.message;
  }
}

TEST(Disturbances, WindAndPayloadAreRejectedByTheIntegralAction) {
  SimOptions o;
  o.disturbance.force_I = Vector3(5.0, -3.0, 0.0);
  o.events.push_back({SimEvent::Kind::kPayloadChange, 2.0, 0, 1.0});
  const SimResult r = run("hexarotor", Scenario::kHover, 40, o);
  ASSERT_TRUE(r.metrics.stable) << r.message;
  EXPECT_LT(r.metrics.final_position_error_m, 0.02);
  // Static check: the extra kilogram needs (m + 1)/m times the input.
  const double m = 6 * 1.7;
  EXPECT_NEAR(r.metrics.mean_motor_input, r.hover_input_pinv_mean * (m + 1.0) / m, 0.004);
}

TEST(Invariance, RotationBy120DegreesPreservesScalarResults) {
  const Configuration c = builtin("tetra-deca");
  SimOptions o;
  o.scenario = Scenario::kYawStep;
  o.duration_s = 10;
  const SimResult a = simulate(plant_from_configuration(c), o);
  const SimResult b = simulate(plant_from_configuration(c.rotated_120()), o);
  EXPECT_NEAR(a.metrics.mean_motor_input, b.metrics.mean_motor_input, 1e-6);
  EXPECT_NEAR(a.metrics.max_yaw_error_deg, b.metrics.max_yaw_error_deg, 1e-3);
  EXPECT_NEAR(a.metrics.yaw_rms_error_deg, b.metrics.yaw_rms_error_deg, 1e-3);
}

TEST(Allocators, LibraryRealtimeAllocatorsFlyTheSameManoeuvres) {
  // The allocation library's real-time allocators (sequential desaturation, box WLS) plugged into
  // the loop: unsaturated commands are allocated exactly by all of them, so the nominal
  // translation matches the matrix allocator's. (Short runs: the WLS active set costs ~0.1 ms
  // per call for 16 rotors, see bench/sim_bench.cpp.)
  SimOptions o;
  const SimResult ref = run("array-4x4", Scenario::kTranslate, 4, o);
  for (RealtimeAllocator k : {RealtimeAllocator::kSequential, RealtimeAllocator::kWls}) {
    o.allocator_factory = realtime_allocator_factory(k);
    const SimResult r = run("array-4x4", Scenario::kTranslate, 4, o);
    ASSERT_TRUE(r.metrics.stable) << to_string(k) << ": " << r.message;
    EXPECT_NE(r.allocator_name.find(to_string(k)), std::string::npos);
    EXPECT_NEAR(r.samples.back().x.x(), ref.samples.back().x.x(), 1e-3) << to_string(k);
    EXPECT_NEAR(r.metrics.mean_motor_input, ref.metrics.mean_motor_input, 1e-3) << to_string(k);
  }
  // And the failure scenario with re-allocation through the library's WLS allocator.
  SimOptions f;
  f.allocator_factory = realtime_allocator_factory(RealtimeAllocator::kWls);
  const SimResult r = run("array-4x4", Scenario::kFailure, 4, f);
  EXPECT_TRUE(r.metrics.stable) << r.message;
  EXPECT_TRUE(r.reallocated);
}

TEST(Noise, SeededNoiseIsReproducible) {
  SimOptions o;
  o.noise.enabled = true;
  o.noise.seed = 7;
  const SimResult a = run("quadrotor", Scenario::kHover, 3, o);
  const SimResult b = run("quadrotor", Scenario::kHover, 3, o);
  o.noise.seed = 8;
  const SimResult c = run("quadrotor", Scenario::kHover, 3, o);
  EXPECT_EQ(a.samples.back().x, b.samples.back().x);
  EXPECT_NE(a.samples.back().x, c.samples.back().x);
}

TEST(Options, BadInputNamesTheField) {
  SimOptions o;
  o.duration_s = -1.0;
  try {
    (void)run("quadrotor", Scenario::kHover, -1.0, o);
    FAIL() << "expected InputError";
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "duration_s: must be finite and > 0, got -1.000000");
  }
  try {
    (void)scenario_from_string("loop");
    FAIL() << "expected InputError";
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(),
                 "--scenario: unknown scenario 'loop' (expected hover, step, yaw-step, translate or failure)");
  }
  SimOptions f;
  f.failed_rotor = 9;
  try {
    (void)run("quadrotor", Scenario::kFailure, 2.0, f);
    FAIL() << "expected InputError";
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "failed_rotor: must be in [0, 3], got 9");
  }
}

}  // namespace
}  // namespace dodeca::sim
