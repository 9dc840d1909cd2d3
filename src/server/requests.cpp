#include "dodeca/server/requests.hpp"

#include <optional>

#include "dodeca/api/evaluate.hpp"
#include "dodeca/api/json.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/config/json_text.hpp"
#include "dodeca/status.hpp"

namespace dodeca::server {

using nlohmann::json;

json parse_body(const std::string& body) {
  json j;
  try {
    j = parse_json_strict(body, "request body");  // as files: UTF-8, no duplicate keys, no overflow
  } catch (const InputError& e) {
    const std::string what = e.what();  // a duplicate key names its JSON path already
    throw InputError(what.rfind("not ", 0) == 0 ? "request body: " + what : what);
  }
  if (!j.is_object()) throw InputError(std::string("request body: expected a JSON object, got ") + j.type_name());
  return j;
}

json evaluate_body(const std::string& body, const ServerOptions& o) {
  const json cfg = parse_body(body);
  check_size(cfg, o);
  return api::to_json(api::evaluate(cfg));
}

void check_size(const json& config, const ServerOptions& o) {
  if (config.is_object() && config.contains("modules") && config["modules"].is_array() &&
      config["modules"].size() > static_cast<std::size_t>(o.max_modules))
    throw InputError("modules: " + std::to_string(config["modules"].size()) + " modules, the server accepts at most " +
                     std::to_string(o.max_modules) + " (--max-modules)");
}

Configuration config_of(const json& body, const ServerOptions& o) {
  if (!body.contains("config")) throw InputError("config: missing (a built-in name or a configuration object)");
  const json& c = body["config"];
  if (c.is_string()) {
    const std::string name = c.get<std::string>();
    if (!is_builtin(name)) throw InputError("config: '" + name + "' is not a built-in configuration (GET /api/builtins)");
    return builtin(name);
  }
  if (!c.is_object()) throw InputError(std::string("config: expected a built-in name or a configuration object, got ") + c.type_name());
  check_size(c, o);
  return config_from_json(c);
}

api::AllocateRequest allocate_request(const json& body) {
  api::AllocateRequest q;
  api::read_json_object(q, api::allocate_schema(), body, api::FrontEnd::kHttp, {"config"});
  return q;
}

api::StructureRequest structure_request(const json& body) {
  api::StructureRequest q;
  api::read_json_object(q, api::structure_schema(), body, api::FrontEnd::kHttp, {"config"});
  return q;
}

SimulateCall simulate_request(const json& body, const ServerOptions& o) {
  SimulateCall call;
  auto& q = call.request;
  api::read_json_object(q, api::simulate_schema(), body, api::FrontEnd::kHttp, {"config", "points"});
  if (body.contains("points") && !body["points"].is_null())
    api::set_from_json(&call.points, {"points", "", "samples of the series sent back", {}, {}, {}, ""}, body["points"],
                       "points");
  if (q.duration && *q.duration > o.max_simulate_seconds)
    throw InputError("duration: at most " + api::plain(o.max_simulate_seconds) + " s on this server, got " +
                     api::plain(*q.duration));
  if (!(q.dt >= kMinSimulateDt)) throw InputError("dt: at least " + api::plain(kMinSimulateDt) + " s, got " + api::plain(q.dt));
  if (call.points < 2 || call.points > o.max_series_points)
    throw InputError("points: expected 2.." + std::to_string(o.max_series_points) + ", got " + std::to_string(call.points));
  return call;
}

api::ExportRequest export_request(const json& body, const std::string& format) {
  api::ExportRequest q;
  if (body.contains("format") && body["format"] != format)
    throw InputError("format: the URL names it (/api/export/" + format + "), got " + body["format"].dump());
  // One response holds one file; the C allocator is two (dodeca_allocator.h and .c).
  if (api::is_directory_format(format))
    throw InputError("format " + format + ": writes several files into a directory; use `dodeca export CONFIG --format " +
                     format + " -o DIR` or dodeca.export(cfg, \"" + format + "\", DIR) in Python");
  nlohmann::json options = body;
  options["format"] = format;  // checked against the schema's formats like any other value
  api::read_json_object(q, api::export_schema(), options, api::FrontEnd::kHttp, {"config"});
  return q;
}

api::OptimizeRequest optimize_request(const json& body, const ServerOptions& o) {
  api::OptimizeRequest q;
  bool start = false;
  if (body.contains("start"))
    api::set_from_json(&start, {"start", "", "start from config", {}, {}, {}, ""}, body["start"], "start");
  if (body.contains("config")) {
    const Configuration c = config_of(body, o);
    q.params = c.params();
    q.modules = c.size();
    if (start) q.start = c.modules();
  } else if (start) {
    throw InputError("start: true needs config (the vehicle to start from)");
  }
  api::read_json_object(q, api::optimize_schema(), body, api::FrontEnd::kHttp, {"config", "start"});
  for (const auto& [key, path] : {std::pair<const char*, const std::string&>{"checkpoint", q.checkpoint}, {"resume", q.resume}})
    if (!path.empty())
      throw InputError(std::string(key) + ": the server reads and writes no files; checkpoints are for `dodeca optimize "
                       "--method certify` and Python's dodeca.optimize");
  if (q.modules > o.max_modules)
    throw InputError("modules: at most " + std::to_string(o.max_modules) + " on this server, got " + std::to_string(q.modules));
  if (q.time_limit > o.max_job_seconds)
    throw InputError("time_limit: at most " + api::plain(o.max_job_seconds) + " s on this server, got " + api::plain(q.time_limit));
  if (q.threads > o.max_job_threads)
    throw InputError("threads: at most " + std::to_string(o.max_job_threads) + " on this server, got " + std::to_string(q.threads));
  return q;
}

}  // namespace dodeca::server
