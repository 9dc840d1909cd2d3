// Per-packet latency of `dodeca sitl` over loopback: ArduPilot's servo packet at frame rate 1200 Hz
// sent, the sensor reply received, for the rk4 and mujoco engines (target: p99 <= 200 µs, so that
// SITL's lockstep at 1200 Hz, 833 µs a frame, runs faster than real time). Median, p99 and max of
// kPackets round trips, reported as counters (µs); each includes one frame of physics.

#include <benchmark/benchmark.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "dodeca/api/simulate.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/sim/sitl_server.hpp"

namespace {

using namespace dodeca;
using Clock = std::chrono::steady_clock;

constexpr int kPackets = 12000;  // 10 s of SITL at 1200 Hz

void sitl_latency(benchmark::State& state, const char* name, sim::Engine engine) {
  const Configuration c = builtin(name);
  sim::SitlOptions o;
  o.engine = engine;
  o.mujoco_model = api::engine_model(c, engine, sim::kSitlMaxSubstep);
  sim::SitlVehicle vehicle(sim::plant_from_configuration(c), o);
  sim::SitlServerOptions so;
  so.port = 0;
  sim::SitlServer server(vehicle, so);
  std::thread thread([&] { server.run(); });
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  // A slow climb: 1.05 × the hover input on every module.
  Wrench t_h = Wrench::Zero();
  t_h(kFz) = vehicle_mass(c) * kGravity;
  const VectorX u = 1.05 * (dynamics::pseudo_inverse(actuation_matrix(c)) * t_h);
  sim::ServoPacket p;
  p.frame_rate = 1200;
  for (Eigen::Index i = 0; i < u.size(); ++i)
    p.pwm[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(std::lround(1000.0 + 1000.0 * u(i)));
  char reply[2048];
  std::vector<double> us;
  for (auto _ : state) {
    us.clear();
    for (int k = 0; k < kPackets; ++k) {
      p.frame_count = static_cast<std::uint32_t>(k);
      const std::vector<unsigned char> b = sim::encode_servo_packet(p);
      const auto t0 = Clock::now();
      ::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
      pollfd pfd{fd, POLLIN, 0};
      if (::poll(&pfd, 1, 1000) <= 0 || ::recv(fd, reply, sizeof reply, 0) <= 0) {
        state.SkipWithError("no reply within 1 s");
        break;
      }
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
    p.frame_count = 0;  // the next iteration restarts the vehicle, as a SITL restart would
  }
  so.cancel.request();
  thread.join();
  ::close(fd);
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[static_cast<std::size_t>(0.99 * static_cast<double>(us.size() - 1))];
  state.counters["max_us"] = us.back();
  state.counters["packets"] = static_cast<double>(us.size());
}

void BM_SitlLatency_Rk4_Omni12(benchmark::State& s) { sitl_latency(s, "omni-12", sim::Engine::kRk4); }
void BM_SitlLatency_Mujoco_Omni12(benchmark::State& s) { sitl_latency(s, "omni-12", sim::Engine::kMujoco); }
void BM_SitlLatency_Rk4_Quadrotor(benchmark::State& s) { sitl_latency(s, "quadrotor", sim::Engine::kRk4); }
void BM_SitlLatency_Mujoco_Quadrotor(benchmark::State& s) { sitl_latency(s, "quadrotor", sim::Engine::kMujoco); }

BENCHMARK(BM_SitlLatency_Rk4_Omni12)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SitlLatency_Mujoco_Omni12)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SitlLatency_Rk4_Quadrotor)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SitlLatency_Mujoco_Quadrotor)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
