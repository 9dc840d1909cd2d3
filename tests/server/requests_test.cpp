// Request bodies to api requests: each key reaches its field, unknown keys and wrong types are
// errors naming the key, the server's limits are enforced.

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "dodeca/api/export.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/server/requests.hpp"
#include "dodeca/status.hpp"
#include "../support/input_error.hpp"

namespace dodeca::server {
namespace {

using nlohmann::json;

using dodeca::test_support::input_error_of;

TEST(Requests, BodyMustBeAJsonObject) {
  EXPECT_EQ(input_error_of([] { (void)parse_body("[1, 2]"); }), "request body: expected a JSON object, got array");
  EXPECT_NE(input_error_of([] { (void)parse_body("{\"config\": "); }).find("request body: not valid JSON: "),
            std::string::npos);
}

TEST(Requests, ConfigIsABuiltinOrAnObject) {
  const ServerOptions o;
  EXPECT_EQ(config_of(json{{"config", "tetra-quad"}}, o).modules(), builtin("tetra-quad").modules());
  const json obj = config_to_json(builtin("hexarotor"));
  EXPECT_EQ(config_of(json{{"config", obj}}, o).modules(), builtin("hexarotor").modules());
  EXPECT_EQ(input_error_of([&] { (void)config_of(json::object(), o); }),
            "config: missing (a built-in name or a configuration object)");
  EXPECT_EQ(input_error_of([&] { (void)config_of(json{{"config", "pentacopter"}}, o); }),
            "config: 'pentacopter' is not a built-in configuration (GET /api/builtins)");
  ServerOptions small;
  small.max_modules = 3;
  EXPECT_EQ(input_error_of([&] { (void)config_of(json{{"config", config_to_json(builtin("quadrotor"))}}, small); }),
            "modules: 4 modules, the server accepts at most 3 (--max-modules)");
}

TEST(Requests, KeysReachTheirFields) {
  const auto a = allocate_request(json{{"method", "ellipse"}, {"s", 2.5}, {"max_iterations", 50}, {"global_authority", false}});
  EXPECT_EQ(a.method, "ellipse");
  EXPECT_EQ(a.s, 2.5);
  EXPECT_EQ(a.max_iterations, 50);
  EXPECT_FALSE(a.global_authority);
  const auto s = simulate_request(json{{"scenario", "step"}, {"duration", 3}, {"wind", {1, 0, 0}}, {"points", 20}}, {});
  EXPECT_EQ(s.request.scenario, "step");
  EXPECT_EQ(*s.request.duration, 3.0);
  EXPECT_EQ(s.request.wind->x(), 1.0);
  EXPECT_EQ(s.points, 20);
  EXPECT_EQ(s.request.engine, "rk4");
  EXPECT_EQ(simulate_request(json{{"engine", "mujoco"}}, {}).request.engine, "mujoco");
  const auto q = optimize_request(json{{"config", "quadrotor"}, {"start", true}, {"objective", "thrust"}, {"dof", 4},
                                       {"min_authority", {"tz=0.5"}}, {"time_limit", 5}},
                                  {});
  EXPECT_EQ(q.modules, 4);
  ASSERT_TRUE(q.start.has_value());
  EXPECT_EQ(*q.start, builtin("quadrotor").modules());
  EXPECT_EQ(q.min_authority.size(), 1u);
  EXPECT_EQ(q.time_limit, 5.0);
  // The CLI's rounds rule: none given is the anytime search, iterations alone one round.
  EXPECT_EQ(q.rounds, 0);
  EXPECT_EQ(optimize_request(json{{"iterations", 1000}}, {}).rounds, 1);
  EXPECT_EQ(optimize_request(json{{"iterations", 1000}, {"rounds", 3}}, {}).rounds, 3);
  const auto mip = optimize_request(
      json{{"method", "mip"}, {"node_limit", 7}, {"start_samples", 1000}, {"root_cut_passes", 0}}, {});
  EXPECT_EQ(mip.node_limit, 7);
  EXPECT_EQ(mip.start_samples, 1000);
  EXPECT_EQ(mip.root_cut_passes, 0);
}

TEST(Requests, BadKeysAreNamed) {
  EXPECT_EQ(input_error_of([] { (void)structure_request(json{{"picture", "/tmp/x.png"}}); }),
            "picture: unknown key (expected config, load_case, backend, balanced_only, relative, modal)");
  EXPECT_EQ(input_error_of([] { (void)allocate_request(json{{"s", "big"}}); }), "s: expected a number, got string");
  EXPECT_EQ(input_error_of([] { (void)allocate_request(json{{"max_iterations", 1.5}}); }),
            "max_iterations: expected an integer, got 1.5");
  EXPECT_EQ(input_error_of([] { (void)allocate_request(json{{"sweep_dir", "/tmp"}}); }).substr(0, 22),
            "sweep_dir: unknown key");
  EXPECT_EQ(input_error_of([] { (void)simulate_request(json{{"wind", {1, 2}}}, {}); }),
            "wind: expected 3 numbers (N, inertial frame), got 2");
  EXPECT_EQ(input_error_of([] {
              (void)optimize_request(json{{"method", "certify"}, {"checkpoint", "/tmp/state.json"}}, {});
            }),
            "checkpoint: the server reads and writes no files; checkpoints are for `dodeca optimize --method certify` "
            "and Python's dodeca.optimize");
  EXPECT_EQ(input_error_of([] { (void)optimize_request(json{{"start", true}}, {}); }),
            "start: true needs config (the vehicle to start from)");
}

TEST(Requests, ServerLimits) {
  ServerOptions o;
  o.max_simulate_seconds = 10;
  o.max_job_seconds = 60;
  EXPECT_EQ(input_error_of([&] { (void)simulate_request(json{{"duration", 11}}, o); }),
            "duration: at most 10 s on this server, got 11");
  EXPECT_EQ(input_error_of([&] { (void)simulate_request(json{{"dt", 5e-5}}, o); }), "dt: at least 0.0001 s, got 5e-05");
  // Beyond what any front end allows, the schema's range (naming the key) comes first.
  EXPECT_EQ(input_error_of([&] { (void)simulate_request(json{{"dt", 1e-6}}, o); }),
            "dt: 1e-06 is out of range (allowed 1e-05 to 0.02 s)");
  EXPECT_EQ(input_error_of([&] { (void)optimize_request(json{{"time_limit", 61}}, o); }),
            "time_limit: at most 60 s on this server, got 61");
  EXPECT_EQ(input_error_of([&] { (void)optimize_request(json{{"threads", 3}}, o); }),
            "threads: at most 2 on this server, got 3");
}

TEST(Requests, TheDesignersExportButtonsAreTheServersFormats) {
  // The designer lists its export buttons itself (web/src/api.js); every one must be a format the
  // server exports in one response, and none of those may be missing.
  std::ifstream f(std::string(DODECA_SOURCE_DIR) + "/web/src/api.js");
  std::stringstream text;
  text << f.rdbuf();
  const std::string js = text.str();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(js, m, std::regex(R"(EXPORT_FORMATS = \[([^\]]*)\])"))) << "EXPORT_FORMATS not found";
  std::vector<std::string> buttons;
  const std::string list = m[1];
  const std::regex quoted("'([^']*)'");
  for (auto it = std::sregex_iterator(list.begin(), list.end(), quoted); it != std::sregex_iterator(); ++it)
    buttons.push_back((*it)[1]);
  EXPECT_EQ(buttons, api::export_formats());
}

}  // namespace
}  // namespace dodeca::server
