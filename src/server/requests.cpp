#include "dodeca/server/requests.hpp"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>

#include "dodeca/api/evaluate.hpp"
#include "dodeca/api/json.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/config/json_text.hpp"
#include "dodeca/status.hpp"

namespace dodeca::server {
namespace {

using nlohmann::json;

/// The keys of one request object, checked once: unknown keys are errors, each read names its key.
class Fields {
 public:
  Fields(const json& body, std::initializer_list<const char*> allowed) : body_(body) {
    for (const auto& [key, value] : body.items()) {
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        throw InputError(key + ": unknown key (expected " + list + ")");
      }
    }
  }
  [[nodiscard]] bool has(const char* key) const { return body_.contains(key) && !body_[key].is_null(); }

  void get(const char* key, double& out) const {
    if (!has(key)) return;
    const json& v = body_[key];
    if (!v.is_number()) throw InputError(std::string(key) + ": expected a number, got " + v.type_name());
    out = v.get<double>();
    if (!std::isfinite(out)) throw InputError(std::string(key) + ": must be finite");
  }
  /// An optional field: left empty when the key is absent or null, else read as a T.
  template <class T>
  void get(const char* key, std::optional<T>& out) const {
    if (!has(key)) return;
    T value{};
    get(key, value);
    out = value;
  }
  template <class Int>
    requires std::is_integral_v<Int>
  void get(const char* key, Int& out) const {
    if (!has(key)) return;
    const json& v = body_[key];
    if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>()))
      throw InputError(std::string(key) + ": expected an integer, got " + v.dump());
    const double d = v.get<double>();
    if (d < static_cast<double>(std::numeric_limits<Int>::min()) || d > static_cast<double>(std::numeric_limits<Int>::max()))
      throw InputError(std::string(key) + ": " + v.dump() + " is out of range");
    out = static_cast<Int>(d);
  }
  void get(const char* key, bool& out) const {
    if (!has(key)) return;
    if (!body_[key].is_boolean()) throw InputError(std::string(key) + ": expected true or false, got " + body_[key].dump());
    out = body_[key].get<bool>();
  }
  void get(const char* key, std::string& out) const {
    if (!has(key)) return;
    if (!body_[key].is_string()) throw InputError(std::string(key) + ": expected a string, got " + body_[key].type_name());
    out = body_[key].get<std::string>();
  }
  [[nodiscard]] std::vector<double> numbers(const char* key) const {
    return list<double>(key, "numbers", "a finite number",
                        [](const json& x) { return x.is_number() && std::isfinite(x.get<double>()); });
  }
  [[nodiscard]] std::vector<std::string> strings(const char* key) const {
    return list<std::string>(key, "strings", "a string", [](const json& x) { return x.is_string(); });
  }

 private:
  template <class T, class Check>
  [[nodiscard]] std::vector<T> list(const char* key, const char* plural, const char* one, Check ok) const {
    const json& v = body_[key];
    if (!v.is_array()) throw InputError(std::string(key) + ": expected an array of " + plural);
    std::vector<T> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!ok(v[i])) throw InputError(std::string(key) + "[" + std::to_string(i) + "]: expected " + one);
      out.push_back(v[i].get<T>());
    }
    return out;
  }
  const json& body_;
};

}  // namespace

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
  const Fields f(body, {"config", "allocation"});
  api::ExportRequest q;
  q.format = format;
  // One response holds one file; the C allocator is two (dodeca_allocator.h and .c).
  if (api::is_directory_format(format))
    throw InputError("format " + format + ": writes several files into a directory; use `dodeca export CONFIG --format " +
                     format + " -o DIR` or dodeca.export(cfg, \"" + format + "\", DIR) in Python");
  f.get("allocation", q.allocation);
  return q;
}

api::OptimizeRequest optimize_request(const json& body, const ServerOptions& o) {
  const Fields f(body, {"config", "start", "modules", "dof", "objective", "method", "time_limit", "threads", "seed",
                        "iterations", "rounds", "min_authority", "layers", "wake", "hover", "s", "graph_radius",
                        "warm_start", "max_hover_deflection", "node_limit", "start_samples", "root_cut_passes"});
  api::OptimizeRequest q;
  bool start = false;
  f.get("start", start);
  if (body.contains("config")) {
    const Configuration c = config_of(body, o);
    q.params = c.params();
    q.modules = c.size();
    if (start) q.start = c.modules();
  } else if (start) {
    throw InputError("start: true needs config (the vehicle to start from)");
  }
  f.get("modules", q.modules);
  f.get("dof", q.dof);
  f.get("objective", q.objective);
  f.get("method", q.method);
  f.get("time_limit", q.time_limit);
  f.get("threads", q.threads);
  f.get("seed", q.seed);
  f.get("iterations", q.iterations);
  std::optional<int> rounds;
  f.get("rounds", rounds);
  q.rounds = api::rounds_or_default(rounds, f.has("iterations"));
  if (f.has("min_authority"))
    for (const auto& kv : f.strings("min_authority")) q.min_authority.push_back(api::parse_min_authority(kv));
  f.get("layers", q.layers);
  f.get("wake", q.wake);
  f.get("hover", q.hover);
  f.get("s", q.s);
  f.get("graph_radius", q.graph_radius);
  f.get("warm_start", q.warm_start);
  f.get("max_hover_deflection", q.max_hover_deflection);
  f.get("node_limit", q.node_limit);
  f.get("start_samples", q.start_samples);
  f.get("root_cut_passes", q.root_cut_passes);
  if (q.modules > o.max_modules)
    throw InputError("modules: at most " + std::to_string(o.max_modules) + " on this server, got " + std::to_string(q.modules));
  if (q.time_limit > o.max_job_seconds)
    throw InputError("time_limit: at most " + api::plain(o.max_job_seconds) + " s on this server, got " + api::plain(q.time_limit));
  if (q.threads > o.max_job_threads)
    throw InputError("threads: at most " + std::to_string(o.max_job_threads) + " on this server, got " + std::to_string(q.threads));
  return q;
}

}  // namespace dodeca::server
