// Load on loopback, bounded in count: 4 client threads × 2 500 requests, valid and invalid
// mixed, every answer checked; no 5xx; the server's resident memory after the run within a
// stated bound of what it was after a warm-up.

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <thread>
#include <vector>

#include "dodeca/api/evaluate.hpp"
#include "dodeca/api/info.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "test_server.hpp"

namespace dodeca::server::testing {
namespace {

using nlohmann::json;

constexpr int kThreads = 4;
constexpr int kRequestsPerThread = 2500;
constexpr int kWarmUp = 200;
/// Resident memory may grow by at most this much between the warm-up and the end: allocator
/// caches and thread stacks settle in the warm-up; a leak of even 1 KiB per request (10 MiB
/// over the run) would show against the server's own few MiB of state.
constexpr long kMaxGrowthKiB = 24 * 1024;

long resident_kib() {
  std::ifstream in("/proc/self/status");
  std::string key;
  long v = -1;
  while (in >> key)
    if (key == "VmRSS:") {
      in >> v;
      break;
    }
  return v;
}

struct Case {
  std::string method, path, body;
  int status;
  std::function<bool(const json&)> check;
};

std::vector<Case> cases(int port) {
  const json quad = config_to_json(builtin("quadrotor")), tetra = config_to_json(builtin("tetra-quad"));
  json invalid = quad;
  invalid["modules"][1]["lattice"] = {1, 0, 0};
  const json e_quad = api::to_json(api::evaluate(quad)), e_tetra = api::to_json(api::evaluate(tetra));
  const json builtins = api::builtins_json();
  (void)port;
  return {
      {"POST", "/api/evaluate", quad.dump(), 200, [e_quad](const json& j) { return j == e_quad; }},
      {"POST", "/api/evaluate", tetra.dump(), 200, [e_tetra](const json& j) { return j == e_tetra; }},
      {"POST", "/api/evaluate", invalid.dump(), 200,
       [](const json& j) { return !j["valid"].get<bool>() && j["error"]["path"] == "modules[1].lattice"; }},
      {"POST", "/api/evaluate", "{\"modules\": [", 400, [](const json& j) { return j["error"]["kind"] == "input"; }},
      {"GET", "/api/builtins", "", 200, [builtins](const json& j) { return j == builtins; }},
      {"GET", "/api/nowhere", "", 404, [](const json& j) { return j["error"]["kind"] == "not_found"; }},
      {"GET", "/api/evaluate", "", 405, [](const json& j) { return j["error"]["kind"] == "method_not_allowed"; }},
      {"POST", "/api/allocate", json{{"config", "quadrotor"}, {"method", "circle"}}.dump(), 400,
       // The key as HTTP spells it, not the CLI's --method.
       [](const json& j) { return j["error"]["message"].get<std::string>().rfind("method: ", 0) == 0; }},
  };
}

TEST(ServerLoad, FourClientsTenThousandMixedRequests) {
  RunningServer s;
  const std::vector<Case> all = cases(s.port());
  std::atomic<int> wrong{0}, server_errors{0}, done{0};
  std::mutex first_mutex;
  std::string first_wrong;
  long after_warm_up = 0;
  auto client_loop = [&](int t, int count, int offset) {
    auto c = s.client();
    c->set_keep_alive(true);
    for (int i = 0; i < count; ++i) {
      const Case& k = all[static_cast<std::size_t>((i + offset + t) % static_cast<int>(all.size()))];
      const auto r = k.method == "GET" ? c->Get(k.path.c_str()) : c->Post(k.path.c_str(), k.body, "application/json");
      bool ok = r && r->status == k.status;
      if (r && r->status >= 500) ++server_errors;
      if (ok) {
        try {
          ok = k.check(json::parse(r->body));
        } catch (const std::exception&) {
          ok = false;
        }
      }
      if (!ok && wrong++ == 0) {
        std::lock_guard g(first_mutex);
        first_wrong = k.method + " " + k.path + " -> " + (r ? std::to_string(r->status) + " " + r->body.substr(0, 300) : "no response");
      }
      ++done;
    }
  };
  client_loop(0, kWarmUp, 0);
  after_warm_up = resident_kib();
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) threads.emplace_back(client_loop, t, kRequestsPerThread, kWarmUp);
  for (auto& th : threads) th.join();
  const long at_end = resident_kib();
  EXPECT_EQ(done.load(), kWarmUp + kThreads * kRequestsPerThread);
  EXPECT_EQ(wrong.load(), 0) << first_wrong;
  EXPECT_EQ(server_errors.load(), 0);
  ASSERT_GT(after_warm_up, 0);
#if !defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer freed memory sits in its quarantine (256 MB by default), so resident
  // memory grows without a leak; LeakSanitizer checks leaks there instead.
  EXPECT_LT(at_end - after_warm_up, kMaxGrowthKiB) << "resident memory " << after_warm_up << " KiB -> " << at_end << " KiB";
#endif
  RecordProperty("rss_after_warm_up_kib", std::to_string(after_warm_up));
  RecordProperty("rss_at_end_kib", std::to_string(at_end));
}

}  // namespace
}  // namespace dodeca::server::testing
