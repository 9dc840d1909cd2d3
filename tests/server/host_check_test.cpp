// The DNS-rebinding check as pure functions: which Host and Origin values name the server.

#include <gtest/gtest.h>

#include "dodeca/server/host_check.hpp"

namespace dodeca::server {
namespace {

TEST(HostCheck, LoopbackServerAcceptsItsLoopbackNamesWithItsPort) {
  const ServerOptions o;  // 127.0.0.1
  const auto names = accepted_host_names(o);
  for (const char* h : {"127.0.0.1:8080", "localhost:8080", "LOCALHOST:8080", "[::1]:8080"})
    EXPECT_TRUE(host_allowed(h, names, 8080)) << h;
  for (const char* h : {"127.0.0.1:8081", "evil.example:8080", "127.0.0.1", "localhost.evil.example:8080", "",
                        "127.0.0.1:8080.evil.example"})
    EXPECT_FALSE(host_allowed(h, names, 8080)) << h;
}

TEST(HostCheck, OriginMustBeHttpAndTheServer) {
  const auto names = accepted_host_names(ServerOptions{});
  EXPECT_TRUE(origin_allowed("", names, 8080));  // no Origin header: same-origin navigation, curl
  EXPECT_TRUE(origin_allowed("http://localhost:8080", names, 8080));
  EXPECT_FALSE(origin_allowed("null", names, 8080));
  EXPECT_FALSE(origin_allowed("https://localhost:8080", names, 8080));
  EXPECT_FALSE(origin_allowed("http://evil.example:8080", names, 8080));
  EXPECT_FALSE(origin_allowed("http://localhost:9999", names, 8080));
}

TEST(HostCheck, OtherAddressesOnlyWhenGiven) {
  ServerOptions o;
  o.host = "192.0.2.7";
  o.allow_hosts = {"designer.lan"};
  const auto names = accepted_host_names(o);
  EXPECT_TRUE(host_allowed("192.0.2.7:80", names, 80));
  EXPECT_TRUE(host_allowed("192.0.2.7", names, 80));
  EXPECT_TRUE(host_allowed("designer.lan:80", names, 80));
  EXPECT_FALSE(host_allowed("localhost:80", names, 80));  // not bound to loopback
  o.host = "::1";
  EXPECT_TRUE(host_allowed("[::1]:8080", accepted_host_names(o), 8080));
}

TEST(HostCheck, LoopbackAddresses) {
  for (const char* h : {"127.0.0.1", "127.1.2.3", "::1", "localhost"}) EXPECT_TRUE(is_loopback(h)) << h;
  for (const char* h : {"0.0.0.0", "::", "192.168.1.10", "10.0.0.1", "example.org", ""}) EXPECT_FALSE(is_loopback(h)) << h;
  EXPECT_TRUE(is_loopback(ServerOptions{}.host));  // the default binds loopback
}

TEST(ServerOptions, ValidateNamesTheOption) {
  ServerOptions o;
  EXPECT_EQ(o.validate(), "");
  o.port = 70000;
  EXPECT_EQ(o.validate(), "--port: expected 0..65535, got 70000");
  o = {};
  o.max_event_streams = 8;
  EXPECT_NE(o.validate().find("--max-event-streams"), std::string::npos);
}

}  // namespace
}  // namespace dodeca::server
