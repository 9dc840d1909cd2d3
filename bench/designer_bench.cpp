// Latency of the designer's live panel: POST /api/evaluate of a 16-module vehicle over loopback
// (target: p99 <= 5 ms on the 2-core reference machine), the same call without HTTP, and the
// requests per second of 1 and 2 concurrent clients. Median and p99 are computed from the
// latencies of kRequests requests and reported as counters (ms).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include "dodeca/api/evaluate.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/server/server.hpp"

#include <httplib.h>  // after the Eigen-based headers: <resolv.h> defines `_res`
#undef _res

namespace {

using namespace dodeca;
using Clock = std::chrono::steady_clock;

constexpr int kRequests = 2000;

struct Server {
  server::DesignerServer srv{[] {
    server::ServerOptions o;
    o.port = 0;
    return o;
  }()};
  int port = srv.bind();
  std::thread thread{[this] { srv.run(); }};
  ~Server() {
    srv.stop();
    thread.join();
  }
};

void report(benchmark::State& state, std::vector<double> ms, double wall_s, int requests) {
  std::sort(ms.begin(), ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["p99_ms"] = ms[static_cast<std::size_t>(0.99 * static_cast<double>(ms.size() - 1))];
  state.counters["max_ms"] = ms.back();
  state.counters["requests_per_s"] = requests / wall_s;
}

/// `clients` threads each post the vehicle kRequests / clients times.
void http_evaluate(benchmark::State& state, const char* name, int clients) {
  Server s;
  const std::string body = config_to_json(builtin(name)).dump();
  for (auto _ : state) {
    std::vector<std::vector<double>> per(static_cast<std::size_t>(clients));
    const auto t0 = Clock::now();
    std::vector<std::thread> threads;
    for (int k = 0; k < clients; ++k)
      threads.emplace_back([&, k] {
        httplib::Client c("127.0.0.1", s.port);
        c.set_tcp_nodelay(true);
        c.set_keep_alive(true);
        for (int i = 0; i < kRequests / clients; ++i) {
          const auto a = Clock::now();
          const auto r = c.Post("/api/evaluate", body, "application/json");
          if (!r || r->status != 200) state.SkipWithError("evaluate failed");
          per[static_cast<std::size_t>(k)].push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
        }
      });
    for (auto& t : threads) t.join();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    std::vector<double> all;
    for (auto& v : per) all.insert(all.end(), v.begin(), v.end());
    report(state, all, wall, static_cast<int>(all.size()));
  }
}

void BM_HttpEvaluate_TetraHexadeca16(benchmark::State& s) { http_evaluate(s, "tetra-hexadeca", 1); }
void BM_HttpEvaluate_Array4x4_16(benchmark::State& s) { http_evaluate(s, "array-4x4", 1); }
void BM_HttpEvaluate_TetraHexadeca16_2Clients(benchmark::State& s) { http_evaluate(s, "tetra-hexadeca", 2); }

/// The evaluation alone (no HTTP, no JSON text): what the server adds is the difference.
void BM_ApiEvaluate_TetraHexadeca16(benchmark::State& state) {
  const nlohmann::json cfg = config_to_json(builtin("tetra-hexadeca"));
  std::vector<double> ms;
  const auto t0 = Clock::now();
  for (auto _ : state) {
    const auto a = Clock::now();
    benchmark::DoNotOptimize(api::to_json(api::evaluate(cfg)).dump());
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
  }
  report(state, ms, std::chrono::duration<double>(Clock::now() - t0).count(), static_cast<int>(ms.size()));
}

BENCHMARK(BM_HttpEvaluate_TetraHexadeca16)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_HttpEvaluate_Array4x4_16)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_HttpEvaluate_TetraHexadeca16_2Clients)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ApiEvaluate_TetraHexadeca16)->Iterations(kRequests)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
