// `dodeca serve`: the interactive vehicle designer in the browser (docs/designer.md).

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <filesystem>
#include <ctime>
#include <iostream>
#include <thread>

#include "command_registry.hpp"
#include "dodeca/server/server.hpp"

namespace dodeca::cli {
namespace {

/// How often the signal thread looks whether the server stopped on its own.
constexpr long kSignalPollNs = 200'000'000;

struct ServeOptions {
  server::ServerOptions server;
};

/// Serves until SIGINT/SIGTERM. The signals are blocked in every thread and taken by one thread
/// with sigtimedwait, so stopping runs as ordinary code (cancel jobs, join, close), not inside an
/// asynchronous signal handler.
ExitCode serve(ServeOptions opt) {
  // The page is optional: without node the build has no web/ and the API is served alone.
  std::error_code ec;
  if (opt.server.web_dir == server::default_web_dir() && !std::filesystem::is_directory(opt.server.web_dir, ec))
    opt.server.web_dir.clear();
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // inherited by every thread started below
  server::DesignerServer srv(opt.server);
  srv.bind();
  if (!server::is_loopback(opt.server.host))
    std::cout << "dodeca serve: warning: listening on " << opt.server.host
              << ", reachable from other machines; the API has no authentication\n";
  if (opt.server.web_dir.empty()) std::cout << "dodeca serve: no web folder: serving the JSON API only\n";
  std::cout << "dodeca serve: designer at " << srv.url() << " (Ctrl-C stops)" << std::endl;
  std::atomic<bool> finished{false};
  std::atomic<int> cancelled{-1};
  std::thread signals([&] {
    const timespec poll{0, kSignalPollNs};
    while (!finished) {
      if (sigtimedwait(&set, nullptr, &poll) > 0) {
        cancelled = srv.stop();
        return;
      }
    }
  });
  srv.run();
  finished = true;
  signals.join();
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
  cmd->add_option("--web-dir", o.web_dir, "folder of the built page (default: the build tree's web/)");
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
