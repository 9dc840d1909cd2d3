#pragma once
/// @file The designer's HTTP server (`dodeca serve`, docs/designer.md): the page built from
/// web/ and a JSON API over the api module's entry points, on cpp-httplib.
///
/// Hardening: binds loopback unless told otherwise; a request whose Host or Origin does not name
/// the server gets 403 (host_check.hpp); bodies over max_body_bytes get 413, malformed JSON or an
/// invalid configuration 400, unknown paths 404, wrong methods 405; a computing request not done
/// within request_time_limit_s gets 503; the job queue is bounded (429); no request reads or
/// writes a file (the page is read into memory at start); every exception of a handler becomes a
/// 500 with its message.

#include <memory>
#include <string>

#include "dodeca/server/server_options.hpp"

namespace dodeca::server {

class DesignerServer {
 public:
  /// @throws InputError for invalid options or an unreadable web_dir.
  explicit DesignerServer(ServerOptions options);
  ~DesignerServer();
  DesignerServer(const DesignerServer&) = delete;
  DesignerServer& operator=(const DesignerServer&) = delete;

  /// Binds the socket and returns the port (the chosen one for port 0).
  /// @throws InputError naming --host/--port when the address cannot be bound.
  int bind();
  /// Serves until stop() (call bind() first). Returns when the listener has closed.
  void run();
  /// Stops: cancels every optimisation job through its CancelToken, waits for the worker, and
  /// closes the listener (requests in progress are answered first). Thread-safe; idempotent.
  /// Returns the number of jobs cancelled.
  int stop();

  [[nodiscard]] int port() const;
  /// http://host:port/ (IPv6 literals in brackets).
  [[nodiscard]] std::string url() const;
  [[nodiscard]] const ServerOptions& options() const;

  struct Impl;  ///< defined in src/server (httplib stays out of this header)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace dodeca::server
