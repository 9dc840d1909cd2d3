// The /api/... handlers: parse the body (requests.hpp), call the api module's entry point under
// the request time limit, answer JSON. Exceptions map to statuses in `guarded`; anything else
// reaches httplib's exception handler (500).

#include <chrono>
#include <regex>
#include <thread>

#include "dodeca/api/allocate.hpp"
#include "dodeca/api/evaluate.hpp"
#include "dodeca/api/export.hpp"
#include "dodeca/api/schema.hpp"
#include "dodeca/api/frame_shape.hpp"
#include "dodeca/api/info.hpp"
#include "dodeca/api/json.hpp"
#include "dodeca/api/optimize.hpp"
#include "dodeca/api/simulate.hpp"
#include "dodeca/api/structure.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/server/requests.hpp"
#include "dodeca/status.hpp"
#include "server_impl.hpp"

namespace dodeca::server {
namespace {

using nlohmann::json;
using Impl = DesignerServer::Impl;

/// How long an /events stream waits for a change before it sends a keep-alive comment.
constexpr std::chrono::milliseconds kEventPoll{1000};

struct Route {
  std::regex pattern;
  std::vector<std::string> methods;
};

const std::vector<Route>& routes() {
  static const std::vector<Route> kRoutes{
      {std::regex("/api/builtins"), {"GET"}},
      {std::regex("/api/config/[^/]+"), {"GET"}},
      {std::regex("/api/evaluate"), {"POST"}},
      {std::regex("/api/allocate"), {"POST"}},
      {std::regex("/api/structure"), {"POST"}},
      {std::regex("/api/simulate"), {"POST"}},
      {std::regex("/api/export/[^/]+"), {"POST"}},
      {std::regex("/api/optimize"), {"POST"}},
      {std::regex("/api/jobs/[^/]+"), {"GET", "DELETE"}},
      {std::regex("/api/jobs/[^/]+/events"), {"GET"}},
  };
  return kRoutes;
}

void guarded(httplib::Response& res, const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    // The library names options as the CLI spells them; over HTTP the key is named.
    const std::string message = api::respelled(e.what(), api::FrontEnd::kHttp);
    send_error(res, 400, "input", message, api::json_path_of(message));
  } catch (const InfeasibleError& e) {
    send_error(res, 422, "infeasible", e.what());
  } catch (const SolverError& e) {
    send_error(res, 422, "solver", e.what());
  } catch (const TimeLimitExceeded& e) {
    send_error(res, 503, "time_limit", e.what());
  } catch (const Busy& e) {
    res.set_header("Retry-After", "1");
    send_error(res, 503, "busy", e.what());
  }
}

json compute(Impl& s, std::function<json()> fn) {
  return s.calls.run(std::move(fn), std::chrono::duration<double>(s.options.request_time_limit_s));
}

std::string export_mime(const std::string& format) {
  if (format == "ardupilot-lua") return "text/x-lua; charset=utf-8";
  if (format == "urdf" || format == "mjcf" || format == "sdf") return "application/xml";
  if (format == "gltf") return "model/gltf+json";
  return "text/plain; charset=utf-8";
}

void add_model_routes(Impl& s) {
  s.http.Get("/api/builtins", [](const httplib::Request&, httplib::Response& res) {
    static const json kBuiltins = api::builtins_json();
    send_json(res, 200, kBuiltins);
  });
  s.http.Get(R"(/api/config/([^/]+))", [](const httplib::Request& req, httplib::Response& res) {
    const std::string name = req.matches[1];
    if (!is_builtin(name)) return send_error(res, 404, "not_found", "no built-in configuration '" + name + "'");
    send_json(res, 200, config_to_json(builtin(name)));
  });
  s.http.Post("/api/evaluate", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      check_size(parse_body(req.body), s.options);  // a bad body is answered at once, not queued
      const std::string body = req.body;
      send_json(res, 200, compute(s, [body, &s] { return evaluate_body(body, s.options); }));
    });
  });
  s.http.Post("/api/allocate", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const json body = parse_body(req.body);
      const auto q = allocate_request(body);
      const Configuration c = config_of(body, s.options);
      send_json(res, 200, compute(s, [c, q] { return api::to_json(api::allocate(c, q)); }));
    });
  });
  s.http.Post("/api/structure", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const json body = parse_body(req.body);
      const auto q = structure_request(body);
      const Configuration c = config_of(body, s.options);
      send_json(res, 200, compute(s, [c, q] {
                  const api::StructureReport r = api::structure(c, q);
                  json j = api::to_json(r);
                  j["shape"] = api::frame_shape_json(r);
                  return j;
                }));
    });
  });
  s.http.Post("/api/simulate", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const json body = parse_body(req.body);
      const SimulateCall call = simulate_request(body, s.options);
      const Configuration c = config_of(body, s.options);
      send_json(res, 200, compute(s, [c, call] {
                  const api::SimulateReport r = api::simulate(c, call.request);
                  return json{{"summary", api::to_json(r)}, {"series", api::series_json(r, call.points)}};
                }));
    });
  });
  s.http.Post(R"(/api/export/([^/]+))", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const json body = parse_body(req.body);
      const auto q = export_request(body, req.matches[1]);
      const Configuration c = config_of(body, s.options);
      const json out = compute(s, [c, q] {
        const api::ExportReport r = api::export_config(c, q);
        return json{{"text", r.text}, {"filename", r.filename}};
      });
      res.status = 200;
      res.set_header("Content-Disposition", "attachment; filename=\"" + out["filename"].get<std::string>() + "\"");
      res.set_content(out["text"].get<std::string>(), export_mime(q.format));
    });
  });
}

void add_job_routes(Impl& s) {
  s.http.Post("/api/optimize", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      api::OptimizeRequest q = optimize_request(parse_body(req.body), s.options);
      const auto id = s.jobs.submit(std::move(q));
      if (!id) {
        res.set_header("Retry-After", "5");
        return send_error(res, 429, "queue_full",
                          "the job queue is full (" + std::to_string(s.options.max_jobs) +
                              " optimisations queued or running, --max-jobs): cancel one or wait");
      }
      send_json(res, 202, {{"id", *id}, {"status_url", "/api/jobs/" + *id}, {"events_url", "/api/jobs/" + *id + "/events"}});
    });
  });
  s.http.Get(R"(/api/jobs/([^/]+))", [&s](const httplib::Request& req, httplib::Response& res) {
    const auto st = s.jobs.status(req.matches[1]);
    if (!st) return send_error(res, 404, "not_found", "no job '" + req.matches[1].str() + "'");
    send_json(res, 200, *st);
  });
  s.http.Delete(R"(/api/jobs/([^/]+))", [&s](const httplib::Request& req, httplib::Response& res) {
    if (!s.jobs.cancel(req.matches[1])) return send_error(res, 404, "not_found", "no job '" + req.matches[1].str() + "'");
    send_json(res, 200, *s.jobs.status(req.matches[1]));
  });
  s.http.Get(R"(/api/jobs/([^/]+)/events)", [&s](const httplib::Request& req, httplib::Response& res) {
    const std::string id = req.matches[1];
    if (!s.jobs.status(id)) return send_error(res, 404, "not_found", "no job '" + id + "'");
    if (++s.event_streams > s.options.max_event_streams) {
      --s.event_streams;
      return send_error(res, 429, "too_many_streams",
                        "at most " + std::to_string(s.options.max_event_streams) + " event streams at once (--max-event-streams)");
    }
    struct Stream {
      std::uint64_t version = ~0ull;
      bool done = false;
    };
    auto st = std::make_shared<Stream>();
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider(
        "text/event-stream",
        [&s, id, st](std::size_t, httplib::DataSink& sink) {
          if (st->done || s.stopping) {
            sink.done();
            return true;
          }
          const auto u = s.jobs.wait(id, st->version, kEventPoll);
          std::string msg;
          if (!u) {
            msg = "event: gone\ndata: {}\n\n";
            st->done = true;
          } else if (u->version != st->version) {
            st->version = u->version;
            st->done = u->finished;
            msg = std::string("event: ") + (u->finished ? "done" : "progress") + "\ndata: " + u->status.dump() + "\n\n";
          } else {
            msg = ": keep-alive\n\n";
          }
          return sink.write(msg.data(), msg.size());
        },
        [&s](bool) { --s.event_streams; });
  });
}

}  // namespace

std::vector<std::string> allowed_methods(const Impl& s, const std::string& path) {
  if (path == "/" || s.assets.count(path)) return {"GET"};
  if (s.options.fault_injection && path == "/api/debug/throw") return {"POST"};
  for (const Route& r : routes())
    if (std::regex_match(path, r.pattern)) return r.methods;
  return {};
}

void add_api_routes(Impl& s) {
  add_model_routes(s);
  add_job_routes(s);
  if (s.options.fault_injection)
    s.http.Post("/api/debug/throw", [](const httplib::Request&, httplib::Response&) {
      throw std::runtime_error("fault injection: a handler threw");
    });
}

}  // namespace dodeca::server
