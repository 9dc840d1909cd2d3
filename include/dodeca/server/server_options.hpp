#pragma once
/// @file Options of the designer's HTTP server (`dodeca serve`, docs/designer.md): where it
/// listens, which Host/Origin values it accepts, and the limits that keep it responsive.

#include <cstddef>
#include <string>
#include <vector>

namespace dodeca::server {

struct ServerOptions {
  std::string host = "127.0.0.1";       ///< address to bind (loopback unless given explicitly)
  int port = 8080;                      ///< 0: any free port (the bound one is reported)
  /// Extra host names accepted in Host/Origin (besides the bound address and, on loopback,
  /// localhost / 127.0.0.1 / [::1]).
  std::vector<std::string> allow_hosts;
  std::string web_dir;                  ///< folder of the built page (empty: API only)
  std::size_t max_body_bytes = 1u << 20;  ///< larger request bodies get 413
  double request_time_limit_s = 30.0;   ///< a computing request not answered by then gets 503
  int http_threads = 8;                 ///< connections served at once
  int read_timeout_s = 10;              ///< a client that sends nothing for this long is dropped
  int write_timeout_s = 10;
  int max_modules = 100;                ///< larger configurations get 400
  double max_simulate_seconds = 120.0;  ///< simulated time of /api/simulate
  int max_series_points = 2000;         ///< samples of the returned time series
  int max_jobs = 4;                     ///< queued + running optimisations; one more gets 429
  int max_finished_jobs = 16;           ///< finished jobs kept for GET (oldest dropped first)
  double max_job_seconds = 600.0;       ///< time limit of one optimisation
  int max_job_threads = 2;              ///< threads of one optimisation
  int max_progress_events = 256;        ///< progress history kept per job
  int max_event_streams = 4;            ///< open /events streams; one more gets 429
  /// Tests only (not a `dodeca serve` option): adds POST /api/debug/throw, a handler that throws,
  /// to check that an exception becomes a 500 and the server keeps serving.
  bool fault_injection = false;
  /// Reason the options are invalid (naming the option as `dodeca serve` spells it), or empty.
  [[nodiscard]] std::string validate() const;
};

/// The folder of the designer page: `<prefix>/share/dodeca/designer` beside an installed `dodeca`
/// (found from the running executable), else the build tree's designer/ (compiled in); empty if neither exists.
[[nodiscard]] std::string default_web_dir();

/// True for an address in 127.0.0.0/8, ::1 or the name localhost.
[[nodiscard]] bool is_loopback(const std::string& host);

}  // namespace dodeca::server
