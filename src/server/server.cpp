#include "dodeca/server/server.hpp"

#include <netinet/tcp.h>

#include <algorithm>
#include <chrono>
#include <regex>
#include <thread>

#include "dodeca/server/host_check.hpp"
#include "dodeca/status.hpp"
#include "server_impl.hpp"

namespace dodeca::server {
namespace {

/// Idle keep-alive connections are closed after this, so that a browser's spare connections do
/// not hold the server's threads.
constexpr int kKeepAliveSeconds = 2;
/// How often stop() looks whether run() has returned.
constexpr auto kStopRetry = std::chrono::milliseconds(10);

bool is_asset_path(const DesignerServer::Impl& s, const std::string& path) {
  return path == "/" || s.assets.count(path) > 0;
}

/// Host/Origin check, 404 and 405, and the page itself — decided before the body is read.
httplib::Server::HandlerResponse pre_route(DesignerServer::Impl& s, const httplib::Request& req, httplib::Response& res) {
  using R = httplib::Server::HandlerResponse;
  res.set_header("X-Content-Type-Options", "nosniff");
  if (!host_allowed(req.get_header_value("Host"), s.host_names, s.port) ||
      !origin_allowed(req.get_header_value("Origin"), s.host_names, s.port) ||
      (req.has_header("Origin") && req.get_header_value("Origin").empty())) {
    send_error(res, 403, "forbidden",
               "Host '" + req.get_header_value("Host") + "'" +
                   (req.has_header("Origin") ? " / Origin '" + req.get_header_value("Origin") + "'" : std::string()) +
                   " does not name this server (protection against DNS rebinding; see --allow-host)");
    return R::Handled;
  }
  const std::vector<std::string> methods = allowed_methods(s, req.path);
  if (methods.empty()) {
    send_error(res, 404, "not_found", "no such path: " + req.path);
    return R::Handled;
  }
  const bool head_as_get = req.method == "HEAD" && std::count(methods.begin(), methods.end(), "GET");
  if (!head_as_get && std::find(methods.begin(), methods.end(), req.method) == methods.end()) {
    std::string allow;
    for (const auto& m : methods) allow += (allow.empty() ? "" : ", ") + m;
    res.set_header("Allow", allow);
    send_error(res, 405, "method_not_allowed", req.method + " " + req.path + ": allowed " + allow);
    return R::Handled;
  }
  if (is_asset_path(s, req.path)) {
    const std::string key = req.path == "/" ? "/index.html" : req.path;
    const auto it = s.assets.find(key);
    if (it == s.assets.end()) {
      res.status = 200;
      res.set_content("<!doctype html><title>dodeca</title><p>The designer page was not built (it needs node and "
                      "npm: see docs/designer.md). The JSON API is served under /api/.</p>",
                      "text/html; charset=utf-8");
      return R::Handled;
    }
    res.set_header("Cache-Control", "no-cache");
    // The page loads only its own files and talks only to this server.
    res.set_header("Content-Security-Policy",
                   "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'; frame-ancestors 'none'");
    res.set_content(it->second.content, it->second.mime);
    return R::Handled;
  }
  res.set_header("Cache-Control", "no-store");
  return R::Unhandled;
}

}  // namespace

void send_json(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& kind, const std::string& message,
                const std::string& path) {
  nlohmann::json e = {{"kind", kind}, {"message", message}};
  if (!path.empty()) e["path"] = path;
  send_json(res, status, {{"error", e}, {"status", status}});
}

DesignerServer::Impl::Impl(ServerOptions o)
    : options(std::move(o)),
      host_names(accepted_host_names(options)),
      jobs(JobLimits{options.max_jobs, options.max_finished_jobs, options.max_progress_events}),
      calls(options.http_threads) {}

DesignerServer::DesignerServer(ServerOptions options) {
  if (std::string why = options.validate(); !why.empty()) throw InputError(why);
  std::map<std::string, Asset> assets;
  if (!options.web_dir.empty()) assets = load_assets(options.web_dir);
  impl_ = std::make_unique<Impl>(std::move(options));
  impl_->assets = std::move(assets);
  Impl& s = *impl_;
  const int threads = s.options.http_threads;
  s.http.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  s.http.set_payload_max_length(s.options.max_body_bytes);
  s.http.set_read_timeout(s.options.read_timeout_s, 0);
  s.http.set_write_timeout(s.options.write_timeout_s, 0);
  s.http.set_keep_alive_timeout(kKeepAliveSeconds);
  // TCP_NODELAY (inherited by the accepted sockets): a response written in two parts would
  // otherwise wait for the client's delayed ACK (40 ms on Linux).
  s.http.set_socket_options([](socket_t sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  });
  s.http.set_pre_routing_handler([&s](const httplib::Request& req, httplib::Response& res) { return pre_route(s, req, res); });
  s.http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    send_error(res, 500, "internal", what);
  });
  // Statuses set by httplib itself (413 for a large body, 400 for a bad request line) get a
  // JSON body like every other error.
  s.http.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    const int st = res.status;
    send_error(res, st, st == 413 ? "too_large" : "http",
               st == 413 ? "request body larger than the server's limit (--max-body)" : "HTTP status " + std::to_string(st));
    return httplib::Server::HandlerResponse::Handled;
  }));
  add_api_routes(s);
}

DesignerServer::~DesignerServer() { stop(); }

int DesignerServer::bind() {
  Impl& s = *impl_;
  if (s.options.port == 0) {
    s.port = s.http.bind_to_any_port(s.options.host);
  } else {
    s.port = s.http.bind_to_port(s.options.host, s.options.port) ? s.options.port : -1;
  }
  if (s.port <= 0)
    throw InputError("--host " + s.options.host + " --port " + std::to_string(s.options.port) +
                     ": cannot listen there (address in use or not on this machine)");
  return s.port;
}

void DesignerServer::run() {
  impl_->run_entered = true;
  if (!impl_->stopping) impl_->http.listen_after_bind();
  impl_->run_done = true;
}

int DesignerServer::stop() {
  Impl& s = *impl_;
  s.stopping = true;
  const int cancelled = s.jobs.shutdown();
  // httplib's stop() acts only on a running listener: a stop() that comes between run()'s check
  // of `stopping` and the listener starting is repeated until run() has returned.
  s.http.stop();
  while (s.run_entered && !s.run_done) {
    std::this_thread::sleep_for(kStopRetry);
    s.http.stop();
  }
  s.calls.drain();
  return cancelled;
}

int DesignerServer::port() const { return impl_->port; }
const ServerOptions& DesignerServer::options() const { return impl_->options; }

std::string DesignerServer::url() const {
  const std::string& h = impl_->options.host;
  const std::string host = h.find(':') != std::string::npos ? "[" + h + "]" : h;
  return "http://" + host + ":" + std::to_string(impl_->port) + "/";
}

}  // namespace dodeca::server
