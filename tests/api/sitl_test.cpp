// api::run_sitl, the `dodeca sitl` verb's entry point, with both engines: the vehicle rests on
// the ground and climbs with the model's specific force; the CSV log is complete after a cancel;
// the options are checked as on every front end.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <cmath>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

#include "../support/ardupilot_json_client.hpp"
#include "dodeca/api/sitl.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/status.hpp"

namespace dodeca::api {
namespace {

using dodeca::test::ArduPilotJsonClient;

/// The port run_sitl listens on; rethrows what it threw if it ended before listening.
int listening_port(std::future<int> port, std::future<SitlReport>& run) {
  while (port.wait_for(std::chrono::milliseconds(10)) != std::future_status::ready)
    if (run.wait_for(std::chrono::milliseconds(0)) == std::future_status::ready) {
      (void)run.get();
      throw std::runtime_error("run_sitl returned before listening");
    }
  return port.get();
}

/// Flies `c` for 0.5 s resting at PWM 1000, then 1 s at 1.25 × its hover input, through run_sitl
/// on an ephemeral port; returns the client's last state and the report.
struct Flight {
  ArduPilotJsonClient::State rest, climb;
  SitlReport report;
};

Flight fly(const Configuration& c, const std::string& engine, const std::string& log) {
  SitlRequest q;
  q.port = 0;
  q.engine = engine;
  q.log = log;
  std::promise<int> port;
  q.on_listening = [&port](int p) { port.set_value(p); };
  const CancelToken cancel = q.cancel;
  auto run = std::async(std::launch::async, [&c, q] { return run_sitl(c, q); });
  ArduPilotJsonClient client(listening_port(port.get_future(), run));
  Flight f;
  for (int i = 0; i < 16; ++i) client.servos[i] = 1000;
  for (int k = 0; k < 600; ++k) EXPECT_TRUE(client.update());
  f.rest = client.state;
  Wrench t_h = Wrench::Zero();
  t_h(kFz) = vehicle_mass(c) * kGravity;
  const VectorX u = 1.25 * (dynamics::pseudo_inverse(actuation_matrix(c)) * t_h);
  for (Eigen::Index i = 0; i < u.size(); ++i) client.servos[i] = static_cast<uint16_t>(std::lround(1000 + 1000 * u(i)));
  for (int k = 0; k < 1200; ++k) EXPECT_TRUE(client.update());
  f.climb = client.state;
  cancel.request();
  f.report = run.get();
  return f;
}

TEST(Sitl, BothEnginesRestThenClimbWithTheModelsSpecificForce) {
  const Configuration c = builtin("hexarotor");
  for (const char* engine : {"rk4", "mujoco"}) {
    const Flight f = fly(c, engine, "");
    EXPECT_FLOAT_EQ(f.rest.imu.accel_body.z, static_cast<float>(-kGravity)) << engine;
    EXPECT_EQ(f.rest.position.z, 0.0) << engine;
    // Thrust 1.25 m g (PWM rounded to 1 µs: 1e-3 of u) over the mass.
    EXPECT_NEAR(f.climb.imu.accel_body.z, -1.25 * kGravity, 0.02) << engine;
    EXPECT_LT(f.climb.position.z, -0.5) << engine;
    EXPECT_NEAR(f.climb.timestamp_s, 1.5, 1e-9) << engine;
    EXPECT_EQ(f.report.stats.frames, 1800u) << engine;
    EXPECT_TRUE(f.report.stats.interrupted);
    EXPECT_EQ(f.report.engine, engine);
  }
}

TEST(Sitl, TheLogIsCompleteAfterACancel) {
  const std::string path = ::testing::TempDir() + "sitl_log_test.csv";
  std::remove(path.c_str());
  const Flight f = fly(builtin("quadrotor"), "rk4", path);
  std::ifstream in(path);
  ASSERT_TRUE(in) << "the log is at its path";
  std::string header, line, last;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,frame_count,north,east,down,", 0), 0u) << header;
  EXPECT_NE(header.find(",on_ground,u0,u1,u2,u3"), std::string::npos) << header;
  long rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 1800);
  EXPECT_EQ(last.rfind("1.5,1799,", 0), 0u) << last;
  EXPECT_EQ(f.report.log, path);
  std::remove(path.c_str());
}

TEST(Sitl, OptionsAreCheckedBeforeListening) {
  const Configuration c = builtin("quadrotor");
  SitlRequest q;
  q.port = 70000;
  EXPECT_THROW((void)run_sitl(c, q), InputError);
  q.port = 0;
  q.pwm_min = 2000;
  q.pwm_max = 1000;
  EXPECT_THROW((void)run_sitl(c, q), InputError);
  q.pwm_min = 1000;
  q.pwm_max = 2000;
  q.engine = "ode";
  EXPECT_THROW((void)run_sitl(c, q), InputError);
  q.engine = "rk4";
  q.log = "/nonexistent-folder/log.csv";
  EXPECT_THROW((void)run_sitl(c, q), InputError);
  // The idle timeout ends a run without Ctrl-C once a packet came.
  q.log.clear();
  q.idle_timeout = 0.2;
  std::promise<int> port;
  q.on_listening = [&port](int p) { port.set_value(p); };
  auto run = std::async(std::launch::async, [&c, q] { return run_sitl(c, q); });
  ArduPilotJsonClient client(listening_port(port.get_future(), run));
  EXPECT_TRUE(client.update());
  const SitlReport r = run.get();
  EXPECT_FALSE(r.stats.interrupted);
  EXPECT_EQ(r.stats.frames, 1u);
}

}  // namespace
}  // namespace dodeca::api
