// `dodeca serve`: the interactive vehicle designer in the browser (docs/designer.md).

#include <signal.h>

#include <atomic>
#include <filesystem>
#include <chrono>
#include <iostream>
#include <thread>

#include "command_registry.hpp"
#include "dodeca/server/server.hpp"

namespace dodeca::cli {
namespace {

/// How often the stopping thread looks for a signal.
constexpr auto kSignalPoll = std::chrono::milliseconds(100);

/// Set by SIGINT/SIGTERM. The handler only stores to a lock-free atomic (async-signal-safe); a
/// thread polls it and stops the server as ordinary code (cancel jobs, join, close). Blocking the
/// signals and waiting for them with sigwait would not do: threads that libraries start before
/// main (OpenBLAS's pool) keep them unblocked, and the default action would kill the process.
std::atomic<bool> g_stop_signal{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int) { g_stop_signal.store(true); }

struct ServeOptions {
  server::ServerOptions server;
};

/// Serves until SIGINT/SIGTERM.
ExitCode serve(ServeOptions opt) {
  // The page is optional: without node the build has no web/ and the API is served alone.
  std::error_code ec;
  if (opt.server.web_dir == server::default_web_dir() && !std::filesystem::is_directory(opt.server.web_dir, ec))
    opt.server.web_dir.clear();
  if (!server::is_loopback(opt.server.host))
    std::cout << "dodeca serve: warning: --host " << opt.server.host
              << " is not a loopback address: the designer is reachable from other machines and the API has no "
                 "authentication"
              << std::endl;
  server::DesignerServer srv(opt.server);
  srv.bind();
  if (opt.server.web_dir.empty()) std::cout << "dodeca serve: no web folder: serving the JSON API only\n";
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::cout << "dodeca serve: designer at " << srv.url() << " (Ctrl-C stops)" << std::endl;
  std::atomic<bool> finished{false};
  std::atomic<int> cancelled{-1};
  std::thread stopper([&] {
    while (!finished) {
      if (g_stop_signal) {
        cancelled = srv.stop();
        return;
      }
      std::this_thread::sleep_for(kSignalPoll);
    }
  });
  srv.run();
  finished = true;
  stopper.join();
  if (cancelled >= 0) std::cout << "dodeca serve: stopped (" << cancelled << " optimisation job(s) cancelled)" << std::endl;
  return ExitCode::kOk;
}

void setup(CLI::App& app, ExitCode* code) {
  auto opt = std::make_shared<ServeOptions>();
  opt->server.web_dir = server::default_web_dir();
  auto& o = opt->server;
  auto* cmd = app.add_subcommand("serve",
                                 "Serve the interactive vehicle designer (a page and a JSON API, docs/designer.md) "
                                 "on http://127.0.0.1:8080/. Ctrl-C stops it, cancelling running optimisations.");
  cmd->add_option("--host", o.host, "address to listen on (default 127.0.0.1; another address prints a warning)");
  cmd->add_option("--port", o.port, "port (default 8080; 0 picks a free one)");
  cmd->add_option("--allow-host", o.allow_hosts, "another host name accepted in Host/Origin headers (repeatable)");
  cmd->add_option("--web-dir", o.web_dir, "folder of the built page (default: the build tree's designer/)");
  cmd->add_option("--max-body", o.max_body_bytes, "largest request body in bytes (default 1 MiB)");
  cmd->add_option("--request-time-limit", o.request_time_limit_s, "seconds a computing request may take (default 30)");
  cmd->add_option("--threads", o.http_threads, "connections served at once (default 8)");
  cmd->add_option("--max-modules", o.max_modules, "largest configuration accepted (default 100)");
  cmd->add_option("--max-jobs", o.max_jobs, "optimisations queued or running at once (default 4)");
  cmd->add_option("--max-job-seconds", o.max_job_seconds, "longest optimisation time limit (default 600)");
  cmd->callback([opt, code] { *code = serve(*opt); });
}

DODECA_REGISTER_COMMAND("serve", setup);

}  // namespace
}  // namespace dodeca::cli
