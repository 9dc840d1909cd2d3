#pragma once
/// @file Protection against DNS rebinding: a web page on another site can make a browser send
/// requests to a loopback server under a host name it controls, but it cannot make the browser
/// send the server's own name in `Host`, nor its own origin in `Origin`. So a request is served
/// only when `Host` names the server (host:port, one of the accepted names) and `Origin`, when
/// present, is `http://` + such a host:port.

#include <string>
#include <vector>

#include "dodeca/server/server_options.hpp"

namespace dodeca::server {

/// The host names the server accepts: the bound address, the loopback names when bound to
/// loopback (localhost, 127.0.0.1, [::1]), and options.allow_hosts. IPv6 literals in brackets.
[[nodiscard]] std::vector<std::string> accepted_host_names(const ServerOptions& options);

/// Whether a `Host` header value is name:port for an accepted name and the bound port
/// (name alone when port is 80). Comparison ignores ASCII case.
[[nodiscard]] bool host_allowed(const std::string& host_header, const std::vector<std::string>& names, int port);

/// Whether an `Origin` header value is http://name:port for an accepted name (an empty value,
/// i.e. no header, is allowed; "null" is not).
[[nodiscard]] bool origin_allowed(const std::string& origin_header, const std::vector<std::string>& names, int port);

}  // namespace dodeca::server
