#pragma once
// A DesignerServer on a free loopback port, served from a thread for the length of a test, and
// an HTTP client for it.

#include <memory>
#include <string>
#include <thread>

#include "dodeca/server/server.hpp"

// After the Eigen-based headers (see src/server/server_impl.hpp): <resolv.h> defines `_res`.
#include <httplib.h>
#undef _res

namespace dodeca::server::testing {

class RunningServer {
 public:
  explicit RunningServer(ServerOptions o = {}) {
    o.port = 0;
    server_ = std::make_unique<DesignerServer>(std::move(o));
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(); });
  }
  ~RunningServer() {
    server_->stop();
    thread_.join();
  }
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] DesignerServer& server() { return *server_; }
  /// A client of this server (Host: 127.0.0.1:port), with a read timeout that no answer of a
  /// working server comes near.
  [[nodiscard]] std::unique_ptr<httplib::Client> client() const {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", port_);
    c->set_read_timeout(120, 0);
    c->set_tcp_nodelay(true);
    return c;
  }

 private:
  std::unique_ptr<DesignerServer> server_;
  int port_ = 0;
  std::thread thread_;
};

}  // namespace dodeca::server::testing
