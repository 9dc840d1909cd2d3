#include "dodeca/server/server_options.hpp"

#include <arpa/inet.h>

#include <cmath>
#include <filesystem>

#include "dodeca/api/json.hpp"

namespace dodeca::server {

std::string default_web_dir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "dodeca" / "designer";
    if (fs::is_regular_file(installed / "index.html", ec)) return installed.string();
  }
#ifdef DODECA_DEFAULT_WEB_DIR
  if (fs::is_directory(DODECA_DEFAULT_WEB_DIR, ec)) return DODECA_DEFAULT_WEB_DIR;
#endif
  return {};
}

bool is_loopback(const std::string& host) {
  if (host == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, host.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;
}

std::string ServerOptions::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (host.empty()) return "--host: must not be empty";
  if (port < 0 || port > 65535) return "--port: expected 0..65535, got " + std::to_string(port);
  if (max_body_bytes < 1024) return "--max-body: expected at least 1024 bytes, got " + std::to_string(max_body_bytes);
  if (!positive(request_time_limit_s))
    return "--request-time-limit: must be finite and > 0 seconds, got " + api::plain(request_time_limit_s);
  if (http_threads < 2 || http_threads > 256) return "--threads: expected 2..256, got " + std::to_string(http_threads);
  if (read_timeout_s < 1 || write_timeout_s < 1) return "--io-timeout: expected at least 1 second";
  if (max_modules < 1 || max_modules > 1000) return "--max-modules: expected 1..1000, got " + std::to_string(max_modules);
  if (!positive(max_simulate_seconds)) return "--max-simulate-seconds: must be finite and > 0";
  if (max_series_points < 2) return "--max-series-points: expected at least 2";
  if (max_jobs < 1 || max_jobs > 64) return "--max-jobs: expected 1..64, got " + std::to_string(max_jobs);
  if (max_finished_jobs < 1) return "--max-finished-jobs: expected at least 1";
  if (!positive(max_job_seconds)) return "--max-job-seconds: must be finite and > 0";
  if (max_job_threads < 1 || max_job_threads > 64) return "--max-job-threads: expected 1..64";
  if (max_progress_events < 1) return "--max-progress-events: expected at least 1";
  if (max_event_streams < 1 || max_event_streams >= http_threads)
    return "--max-event-streams: expected 1.." + std::to_string(http_threads - 1) +
           " (fewer than --threads, so that streams cannot take every connection)";
  return {};
}

}  // namespace dodeca::server
