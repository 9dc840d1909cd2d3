#pragma once
// What the server's translation units share: the httplib server, the job manager, the limits.

#include <atomic>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bounded_call.hpp"
#include "dodeca/server/job_manager.hpp"
#include "dodeca/server/server.hpp"
#include "static_assets.hpp"

// After the Eigen-based headers: glibc's <resolv.h>, which httplib.h includes, defines the macro
// `_res`, a name Eigen uses for variables. The macro is not needed here.
#include <httplib.h>
#undef _res

namespace dodeca::server {

struct DesignerServer::Impl {
  explicit Impl(ServerOptions o);
  ServerOptions options;
  std::vector<std::string> host_names;
  std::map<std::string, Asset> assets;
  httplib::Server http;
  JobManager jobs;
  BoundedCalls calls;
  std::atomic<int> event_streams{0};
  std::atomic<bool> stopping{false};
  std::atomic<bool> run_entered{false}, run_done{false};
  int port = -1;
};

/// {"error": {"kind", "message", "path"?}, "status": code} as the response.
void send_error(httplib::Response& res, int status, const std::string& kind, const std::string& message,
                const std::string& path = {});
/// A JSON response.
void send_json(httplib::Response& res, int status, const nlohmann::json& body);

/// Registers the /api/... handlers.
void add_api_routes(DesignerServer::Impl& s);

/// The route table: the methods allowed on `path` (empty when no route matches).
[[nodiscard]] std::vector<std::string> allowed_methods(const DesignerServer::Impl& s, const std::string& path);

}  // namespace dodeca::server
