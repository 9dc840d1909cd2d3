// The designer's HTTP API on a loopback port: each answer checked against the api entry point
// it wraps, and one test per hardening rule (docs/designer.md).

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "dodeca/api/allocate.hpp"
#include "dodeca/api/evaluate.hpp"
#include "dodeca/api/export.hpp"
#include "dodeca/api/info.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/status.hpp"
#include "test_server.hpp"

namespace dodeca::server::testing {
namespace {

using nlohmann::json;

std::string body_of(const json& j) { return j.dump(); }

/// The status of an answer, -1 when there is none.
int status_of(const httplib::Result& r) { return r ? r->status : -1; }

json post_json(httplib::Client& c, const std::string& path, const json& body, int expected) {
  const auto r = c.Post(path.c_str(), body_of(body), "application/json");
  EXPECT_TRUE(r) << path;
  if (!r) return {};
  EXPECT_EQ(r->status, expected) << path << ": " << r->body;
  return json::parse(r->body);
}

/// Waits (bounded by `polls` × 100 ms) until the job's state is one of `states`.
json wait_state(httplib::Client& c, const std::string& id, std::initializer_list<const char*> states, int polls = 600) {
  json st;
  for (int i = 0; i < polls; ++i) {
    const auto r = c.Get(("/api/jobs/" + id).c_str());
    if (!r || r->status != 200) return {};
    st = json::parse(r->body);
    for (const char* s : states)
      if (st["state"] == s) return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return st;
}

TEST(ServerApi, BuiltinsConfigAndEvaluateAreTheApiObjects) {
  RunningServer s;
  auto c = s.client();
  auto r = c->Get("/api/builtins");
  EXPECT_EQ(status_of(r), 200);
  EXPECT_EQ(json::parse(r->body), api::builtins_json());
  r = c->Get("/api/config/tetra-quad");
  ASSERT_TRUE(r);
  const json cfg = json::parse(r->body);
  EXPECT_EQ(cfg, config_to_json(builtin("tetra-quad")));
  EXPECT_EQ(json::parse(post_json(*c, "/api/evaluate", cfg, 200).dump()), api::to_json(api::evaluate(cfg)));
  r = c->Get("/api/config/pentacopter");
  EXPECT_EQ(status_of(r), 404);
}

TEST(ServerApi, InvalidConfigurationIsReportedByEvaluateAnd400Elsewhere) {
  RunningServer s;
  auto c = s.client();
  json cfg = config_to_json(builtin("quadrotor"));
  cfg["modules"][2]["spin"] = "sideways";
  const json e = post_json(*c, "/api/evaluate", cfg, 200);
  EXPECT_FALSE(e["valid"].get<bool>());
  std::string expected;
  try {
    (void)config_from_json(cfg);
  } catch (const InputError& x) {
    expected = x.what();
  }
  EXPECT_EQ(e["error"]["message"].get<std::string>(), expected);
  EXPECT_EQ(e["error"]["path"].get<std::string>(), "modules[2].spin");
  const json a = post_json(*c, "/api/allocate", {{"config", cfg}}, 400);
  EXPECT_EQ(a["error"]["message"].get<std::string>(), expected);
  EXPECT_EQ(a["error"]["kind"].get<std::string>(), "input");
}

TEST(ServerApi, AllocateStructureSimulateExport) {
  RunningServer s;
  auto c = s.client();
  const json a = post_json(*c, "/api/allocate", {{"config", "hexarotor-6dof"}, {"method", "pinv"}, {"global_authority", false}}, 200);
  api::AllocateRequest q;
  q.method = "pinv";
  q.global_authority = false;
  EXPECT_EQ(a["authority"], api::to_json(api::allocate(builtin("hexarotor-6dof"), q))["authority"]);
  const json st = post_json(*c, "/api/structure", {{"config", "quadrotor"}, {"load_case", "sigma1"}}, 200);
  EXPECT_NEAR(st["sigma1_rel_quadrotor"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(st["shape"]["joints_m"].size(), st["joints"].get<std::size_t>());
  const json sim = post_json(*c, "/api/simulate", {{"config", "quadrotor"}, {"duration", 1.0}, {"points", 11}}, 200);
  EXPECT_EQ(sim["series"]["t"].size(), 11u);
  EXPECT_TRUE(sim["summary"]["stable"].get<bool>());
  const auto r = c->Post("/api/export/urdf", body_of({{"config", "tetra-quad"}}), "application/json");
  EXPECT_EQ(status_of(r), 200);
  EXPECT_EQ(r->get_header_value("Content-Disposition"), "attachment; filename=\"tetra-quad.urdf\"");
  EXPECT_EQ(r->body, api::export_config(builtin("tetra-quad"), {"urdf"}).text);
  const json bad = post_json(*c, "/api/export/stl", {{"config", "tetra-quad"}}, 400);
  EXPECT_NE(bad["error"]["message"].get<std::string>().find("unknown format 'stl'"), std::string::npos);
  // One response holds one file: the C allocator's two are the CLI's and Python's.
  const json two = post_json(*c, "/api/export/c", {{"config", "tetra-quad"}}, 400);
  EXPECT_NE(two["error"]["message"].get<std::string>().find("format c: writes several files into a directory"),
            std::string::npos);
}

TEST(ServerApi, OptimiseJobRunsToTheEndAndStreamsEvents) {
  RunningServer s;
  auto c = s.client();
  const json started = post_json(
      *c, "/api/optimize",
      {{"modules", 4}, {"dof", 4}, {"iterations", 300}, {"threads", 1}, {"time_limit", 60}}, 202);
  const std::string id = started["id"];
  // The event stream ends with a `done` event carrying the final state.
  std::string stream;
  auto events = s.client();
  const auto r = events->Get(("/api/jobs/" + id + "/events").c_str(), [&](const char* d, std::size_t n) {
    stream.append(d, n);
    return true;
  });
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/event-stream");
  const auto done = stream.rfind("event: done\ndata: ");
  ASSERT_NE(done, std::string::npos) << stream.substr(0, 500);
  const json last = json::parse(stream.substr(done + 18, stream.find("\n\n", done) - done - 18));
  EXPECT_EQ(last["state"], "done");
  const json st = wait_state(*c, id, {"done"});
  EXPECT_EQ(st["result"]["modules"].get<int>(), 4);
  EXPECT_GT(st["result"]["value"].get<double>(), 0.0);
  EXPECT_LE(st["history"].size(), 256u);
}

// --- hardening, one test per rule ---

TEST(ServerHardening, DefaultBindsLoopback) {
  RunningServer s;
  EXPECT_EQ(s.server().options().host, "127.0.0.1");
  EXPECT_TRUE(is_loopback(s.server().options().host));
  EXPECT_EQ(s.server().url(), "http://127.0.0.1:" + std::to_string(s.port()) + "/");
}

TEST(ServerHardening, ForeignHostOrOriginGets403) {
  RunningServer s;
  auto c = s.client();
  const std::string port = std::to_string(s.port());
  for (const auto& h : {httplib::Headers{{"Host", "evil.example:" + port}},
                        httplib::Headers{{"Origin", "http://evil.example:" + port}},
                        httplib::Headers{{"Origin", "null"}}}) {
    const auto r = c->Get("/api/builtins", h);
    EXPECT_EQ(status_of(r), 403);
    EXPECT_EQ(json::parse(r->body)["error"]["kind"], "forbidden");
  }
  const auto ok = c->Get("/api/builtins", {{"Host", "localhost:" + port}, {"Origin", "http://localhost:" + port}});
  EXPECT_EQ(status_of(ok), 200);
  const auto post = c->Post("/api/evaluate", {{"Host", "evil.example:" + port}}, config_to_json(builtin("quadrotor")).dump(),
                            "application/json");
  EXPECT_EQ(status_of(post), 403);
}

TEST(ServerHardening, LargeBodyGets413) {
  ServerOptions o;
  o.max_body_bytes = 4096;
  RunningServer s(o);
  auto c = s.client();
  json cfg = config_to_json(builtin("quadrotor"));
  cfg["name"] = std::string(5000, 'x');
  const auto r = c->Post("/api/evaluate", body_of(cfg), "application/json");
  EXPECT_EQ(status_of(r), 413);
  EXPECT_EQ(json::parse(r->body)["error"]["kind"], "too_large");
  cfg["name"] = "small";
  EXPECT_EQ(c->Post("/api/evaluate", body_of(cfg), "application/json")->status, 200);
}

TEST(ServerHardening, MalformedJsonGets400WithTheParserMessage) {
  RunningServer s;
  auto c = s.client();
  const auto r = c->Post("/api/evaluate", "{\"modules\": [", "application/json");
  EXPECT_EQ(status_of(r), 400);
  EXPECT_NE(json::parse(r->body)["error"]["message"].get<std::string>().find("request body: not valid JSON"), std::string::npos);
}

TEST(ServerHardening, UnknownPathGets404AndWrongMethod405) {
  RunningServer s;
  auto c = s.client();
  for (const char* p : {"/api/nothing", "/api/jobs/a/b/c", "/etc/passwd", "/../README.md"}) {
    const auto r = c->Get(p);
    ASSERT_TRUE(r) << p;
    EXPECT_EQ(r->status, 404) << p;
  }
  const auto r = c->Get("/api/evaluate");
  EXPECT_EQ(status_of(r), 405);
  EXPECT_EQ(r->get_header_value("Allow"), "POST");
  const auto d = c->Delete("/api/builtins");
  EXPECT_EQ(status_of(d), 405);
  const auto unknown_job = c->Get("/api/jobs/job-999");
  EXPECT_EQ(status_of(unknown_job), 404);
}

TEST(ServerHardening, SlowRequestGets503AtTheTimeLimit) {
  // 60 simulated seconds at dt = 1e-4 are 600 000 integration steps: far beyond 50 ms anywhere.
  ServerOptions o;
  o.request_time_limit_s = 0.05;
  RunningServer s(o);
  auto c = s.client();
  const json e = post_json(*c, "/api/simulate", {{"config", "array-4x4"}, {"duration", 60}, {"dt", 1e-4}}, 503);
  EXPECT_EQ(e["error"]["kind"], "time_limit");
  EXPECT_EQ(c->Get("/api/builtins")->status, 200);  // still serving
}

TEST(ServerHardening, FullJobQueueGets429AndDeleteCancels) {
  ServerOptions o;
  o.max_jobs = 1;
  RunningServer s(o);
  auto c = s.client();
  const json long_job = {{"modules", 12}, {"iterations", 100000000}, {"time_limit", 300}, {"threads", 1}};
  const std::string id = post_json(*c, "/api/optimize", long_job, 202)["id"];
  const json full = post_json(*c, "/api/optimize", long_job, 429);
  EXPECT_EQ(full["error"]["kind"], "queue_full");
  ASSERT_EQ(wait_state(*c, id, {"running"})["state"], "running");
  const auto d = c->Delete(("/api/jobs/" + id).c_str());
  EXPECT_EQ(status_of(d), 200);
  const json st = wait_state(*c, id, {"done", "cancelled"});
  // Cancelled through its CancelToken: the search ends with what it had (status interrupted).
  if (st["state"] == "done") {
    EXPECT_EQ(st["status"], "interrupted");
  }
  EXPECT_TRUE(st["state"] == "done" || st["state"] == "cancelled") << st.dump();
  post_json(*c, "/api/optimize", {{"modules", 4}, {"dof", 4}, {"iterations", 100}, {"threads", 1}}, 202);  // room again
}

TEST(ServerHardening, JobMemoryIsBounded) {
  ServerOptions o;
  o.max_progress_events = 3;
  o.max_finished_jobs = 1;
  o.max_modules = 20;  // below the library's own limit, so the server's applies
  RunningServer s(o);
  auto c = s.client();
  const json small = {{"modules", 4}, {"dof", 4}, {"iterations", 2000}, {"threads", 1}};
  const std::string a = post_json(*c, "/api/optimize", small, 202)["id"];
  const json st = wait_state(*c, a, {"done", "failed"});
  ASSERT_EQ(st["state"], "done") << st.dump();
  EXPECT_LE(st["history"].size(), 3u);
  EXPECT_GE(st["events"].get<long long>(), static_cast<long long>(st["history"].size()));
  const std::string b = post_json(*c, "/api/optimize", small, 202)["id"];
  ASSERT_EQ(wait_state(*c, b, {"done", "failed"})["state"], "done");
  EXPECT_EQ(c->Get(("/api/jobs/" + a).c_str())->status, 404);  // the older finished job is forgotten
  // Requests beyond the per-job limits never start.
  EXPECT_EQ(post_json(*c, "/api/optimize", {{"modules", 21}}, 400)["error"]["message"],
            "modules: at most 20 on this server, got 21");
  EXPECT_EQ(post_json(*c, "/api/optimize", {{"modules", 101}}, 400)["error"]["message"],
            "modules: 101 is out of range (allowed 1 to 100)");
}

TEST(ServerHardening, NoFileSystemAccessThroughTheApi) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dodeca_web_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "index.html") << "<!doctype html><title>t</title>";
  ServerOptions o;
  o.web_dir = dir.string();
  RunningServer s(o);
  auto c = s.client();
  EXPECT_EQ(c->Get("/")->body, "<!doctype html><title>t</title>");
  // The page is read at start: a file written later is not served, nor anything outside.
  std::ofstream(dir / "later.html") << "secret";
  EXPECT_EQ(c->Get("/later.html")->status, 404);
  EXPECT_EQ(c->Get("/index.html/../../etc/passwd")->status, 404);
  // Options that write files in the CLI do not exist here.
  for (const auto& [path, key] : {std::pair{"/api/allocate", "sweep_dir"}, std::pair{"/api/structure", "picture"},
                                  std::pair{"/api/structure", "vtu"}, std::pair{"/api/export/urdf", "output"}})
    EXPECT_EQ(post_json(*c, path, {{"config", "quadrotor"}, {key, dir.string()}}, 400)["error"]["message"].get<std::string>().substr(0, std::string(key).size() + 14),
              std::string(key) + ": unknown key ");
  // Exports come back in the response and leave the folder as it was.
  const auto before = std::distance(fs::directory_iterator(dir), fs::directory_iterator());
  EXPECT_EQ(c->Post("/api/export/gltf", body_of({{"config", "quadrotor"}}), "application/json")->status, 200);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), before);
  fs::remove_all(dir);
}

TEST(ServerHardening, HandlerExceptionGets500AndServingGoesOn) {
  ServerOptions o;
  o.fault_injection = true;
  RunningServer s(o);
  auto c = s.client();
  for (int i = 0; i < 3; ++i) {
    const auto r = c->Post("/api/debug/throw", "{}", "application/json");
    EXPECT_EQ(status_of(r), 500);
    EXPECT_EQ(json::parse(r->body)["error"]["message"], "fault injection: a handler threw");
    EXPECT_EQ(c->Get("/api/builtins")->status, 200);
  }
  // Without the option the route does not exist.
  RunningServer plain;
  EXPECT_EQ(plain.client()->Post("/api/debug/throw", "{}", "application/json")->status, 404);
}

}  // namespace
}  // namespace dodeca::server::testing
