#include "dodeca/server/host_check.hpp"

#include <algorithm>
#include <cctype>

namespace dodeca::server {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// An address as it appears in a Host header: IPv6 literals in brackets.
std::string as_host_name(const std::string& h) {
  if (h.find(':') != std::string::npos && h.front() != '[') return "[" + h + "]";
  return h;
}

}  // namespace

std::vector<std::string> accepted_host_names(const ServerOptions& o) {
  std::vector<std::string> names{lower(as_host_name(o.host))};
  if (is_loopback(o.host) || o.host == "0.0.0.0" || o.host == "::")
    for (const char* n : {"localhost", "127.0.0.1", "[::1]"}) names.emplace_back(n);
  for (const auto& h : o.allow_hosts) names.push_back(lower(as_host_name(h)));
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

bool host_allowed(const std::string& host_header, const std::vector<std::string>& names, int port) {
  const std::string h = lower(host_header);
  std::string suffix(1, ':');  // not ":" + to_string(port): GCC 12 warns falsely (-Wrestrict)
  suffix += std::to_string(port);
  for (const auto& n : names) {
    if (h == n + suffix) return true;
    if (port == 80 && h == n) return true;
  }
  return false;
}

bool origin_allowed(const std::string& origin_header, const std::vector<std::string>& names, int port) {
  if (origin_header.empty()) return true;
  const std::string o = lower(origin_header);
  const std::string scheme = "http://";
  if (o.rfind(scheme, 0) != 0) return false;
  return host_allowed(o.substr(scheme.size()), names, port);
}

}  // namespace dodeca::server
