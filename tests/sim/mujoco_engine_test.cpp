// The mujoco flight engine against the rk4 engine on a vehicle written here by hand as MJCF (not
// by io::mjcf): the same open-loop trajectory for a rotated, spinning, moving start under varying
// inputs, wind force, body torque and a payload, which checks the state mapping (quaternion order,
// body-local rate, world velocity), the lag, the effectiveness and the loads; and the errors of a
// model that does not match the vehicle.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "dodeca/sim/flight_engine.hpp"
#include "dodeca/sim/mujoco_engine.hpp"
#include "dodeca/sim/simulator.hpp"
#include "dodeca/status.hpp"

namespace dodeca::sim {
namespace {

constexpr double kThrust = 30.0, kTorque = 0.5;

/// Six rotors on a hexagon of radius 0.4 m, alternately tilted ±30° tangentially (6DOF), spins
/// alternating; mass 3 kg, inertia diag(0.2, 0.25, 0.4) with a product of inertia.
struct HandMadeVehicle {
  PlantModel plant;
  std::string mjcf;
  HandMadeVehicle() {
    plant.mass_kg = 3.0;
    plant.inertia_kgm2 << 0.2, 0.01, 0.0, 0.01, 0.25, -0.02, 0.0, -0.02, 0.4;
    plant.M_tt.resize(6, 6);
    std::ostringstream sites, actuators;
    sites.precision(17);
    actuators.precision(17);
    for (int i = 0; i < 6; ++i) {
      const double a = i * M_PI / 3.0, tilt = (i % 2 ? 1.0 : -1.0) * M_PI / 6.0;
      const Vector3 p(0.4 * std::cos(a), 0.4 * std::sin(a), 0.0);
      const Vector3 tangent(-std::sin(a), std::cos(a), 0.0);
      const Vector3 eta = std::cos(tilt) * Vector3::UnitZ() + std::sin(tilt) * tangent;
      const double spin = i % 2 ? 1.0 : -1.0;
      plant.M_tt.col(i) << kThrust * eta, kTorque * spin * eta + kThrust * p.cross(eta);
      sites << "<site name=\"r" << i << "\" pos=\"" << p.x() << " " << p.y() << " 0\" zaxis=\"" << eta.x() << " "
            << eta.y() << " " << eta.z() << "\"/>";
      actuators << "<general site=\"r" << i << "\" gear=\"0 0 " << kThrust << " 0 0 " << spin * kTorque
                << "\" ctrllimited=\"true\" ctrlrange=\"0 1\"/>";
    }
    std::ostringstream s;
    s.precision(17);
    s << "<mujoco><compiler inertiafromgeom=\"false\"/><option gravity=\"0 0 -9.80665\" integrator=\"RK4\"/>"
      << "<worldbody><body name=\"v\"><freejoint/><inertial pos=\"0 0 0\" mass=\"3\" fullinertia=\"0.2 0.25 0.4 0.01 0 -0.02\"/>"
      << sites.str() << "</body></worldbody><actuator>" << actuators.str() << "</actuator></mujoco>";
    mjcf = s.str();
  }
};

RigidBodyState moving_start() {
  RigidBodyState s;
  s.x = Vector3(1.0, -2.0, 3.0);
  s.v = Vector3(0.5, 0.2, -0.3);
  s.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vector3(1.0, 2.0, -0.5).normalized()));
  s.omega = Vector3(0.8, -0.4, 1.1);
  s.u = VectorX::Constant(6, 0.2);
  return s;
}

/// Differences between the engines after 2 s of tumbling flight at step dt.
struct Gap {
  double x, v, q, omega, u;
};

Gap open_loop_gap(double dt) {
  const HandMadeVehicle v;
  RigidBodyIntegrator rk4(v.plant, 0.05);
  MujocoEngine mj(v.plant, 0.05, v.mjcf);
  VectorX w = VectorX::Ones(6);
  w(2) = 0.6;  // a weakened rotor
  rk4.set_effectiveness(w);
  mj.set_effectiveness(w);
  ExternalLoads loads;
  loads.force_I = Vector3(2.0, -1.0, 0.5);
  loads.torque_B = Vector3(0.05, -0.02, 0.03);
  loads.extra_mass_kg = 0.4;
  RigidBodyState a = moving_start(), b = moving_start();
  VectorX u(6);
  const int steps = static_cast<int>(std::lround(2.0 / dt));
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < 6; ++i) u(i) = 0.35 + 0.25 * std::sin(3.0 * k * dt * (i + 1));
    rk4.step(a, u, loads, dt);
    mj.step(b, u, loads, dt);
  }
  EXPECT_GT((a.x - moving_start().x).norm(), 0.5);  // it flew: not two resting states compared
  return {(a.x - b.x).norm(), (a.v - b.v).norm(), a.q.angularDistance(b.q), (a.omega - b.omega).norm(),
          (a.u - b.u).norm()};
}

TEST(MujocoEngine, FollowsTheRk4EngineOpenLoopAndConvergesToIt) {
  // A rotated, spinning, moving start under varying inputs, a weakened rotor, wind, a body torque
  // and a payload. The engines integrate the same equations differently: dodeca's RK4 integrates
  // the quaternion ODE, MuJoCo's RK4 combines stage velocities and turns the body by the
  // exponential of their average, which is second order in the rotation. So the gap shrinks 4× when
  // dt halves; a mapping error (quaternion order, a world-frame rate, a load in the wrong frame)
  // would leave a gap that does not.
  const Gap coarse = open_loop_gap(0.001), fine = open_loop_gap(0.0005);
  EXPECT_LT(coarse.x, 1e-4);
  EXPECT_LT(coarse.q, 1e-4);
  EXPECT_GT(coarse.x / fine.x, 3.5) << coarse.x << " " << fine.x;
  EXPECT_GT(coarse.v / fine.v, 3.5) << coarse.v << " " << fine.v;
  EXPECT_GT(coarse.q / fine.q, 3.5) << coarse.q << " " << fine.q;
  EXPECT_GT(coarse.omega / fine.omega, 3.5) << coarse.omega << " " << fine.omega;
  // The lag is exact in both (RK4's error on an exponential at dt / τ = 0.02 is below 1e-9).
  EXPECT_LT(coarse.u, 1e-9);
}

TEST(MujocoEngine, ARollTorqueShowsAsAPositiveBodyRateX) {
  const HandMadeVehicle v;
  MujocoEngine mj(v.plant, 0.05, v.mjcf);
  RigidBodyState s;
  s.q = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Vector3::UnitZ()));  // yawed: body x ≠ world x
  s.u = VectorX::Zero(6);
  ExternalLoads loads;
  loads.torque_B = Vector3(0.1, 0.0, 0.0);
  mj.step(s, VectorX::Zero(6), loads, 0.01);
  // Ω̇ = J⁻¹τ from rest (the gyroscopic term −Ω × JΩ is second order in the small rate).
  const Vector3 expected = v.plant.inertia_kgm2.inverse() * loads.torque_B * 0.01;
  EXPECT_LT((s.omega - expected).norm(), 1e-6 * expected.norm()) << s.omega.transpose();
  EXPECT_GT(s.omega.x(), 0.0);
}

TEST(MujocoEngine, AModelThatIsNotTheVehicleIsRefused) {
  const HandMadeVehicle v;
  PlantModel heavier = v.plant;
  heavier.mass_kg = 3.5;
  EXPECT_THROW(MujocoEngine(heavier, 0.05, v.mjcf), InputError);
  PlantModel fewer = v.plant;
  fewer.M_tt = v.plant.M_tt.leftCols(5);
  EXPECT_THROW(MujocoEngine(fewer, 0.05, v.mjcf), InputError);
  try {
    MujocoEngine(v.plant, 0.05, "<mujoco><worldbody><body><geom type=\"sphere\"/></worldbody></mujoco>");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("mujoco: MuJoCo refused the model: ", 0), 0u) << e.what();
  }
  EXPECT_THROW(MujocoEngine(v.plant, 0.05, ""), InputError);
}

TEST(MujocoEngine, EngineNamesAndTheirErrors) {
  EXPECT_EQ(engine_from_string("rk4"), Engine::kRk4);
  EXPECT_EQ(engine_from_string("mujoco"), Engine::kMujoco);
  EXPECT_EQ(engine_names(), (std::vector<std::string>{"rk4", "mujoco"}));
  try {
    (void)engine_from_string("ode");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--engine: unknown engine 'ode' (expected rk4 or mujoco)");
  }
  SimOptions o;
  o.engine = Engine::kMujoco;
  EXPECT_EQ(o.validate(), "mujoco_model: the mujoco engine needs the vehicle's MJCF model (io::mjcf)");
}

}  // namespace
}  // namespace dodeca::sim
