// Which Host and Origin headers name the server, for loopback, wildcard and named binds.
#include "camruler/server/host_policy.h"

#include <gtest/gtest.h>

namespace camruler::server {
namespace {

TEST(HostPolicy, ALoopbackServerAcceptsTheLoopbackNamesWithItsPort) {
  const HostPolicy policy("127.0.0.1", 8080);
  for (const char* host : {"127.0.0.1:8080", "localhost:8080", "LocalHost:8080", "[::1]:8080"})
    EXPECT_TRUE(policy.host_allowed(host)) << host;
  for (const char* host : {"127.0.0.1", "127.0.0.1:8081", "attacker.example:8080",
                           "192.168.1.5:8080", "127.0.0.1:8080/x", "user@127.0.0.1:8080",
                           "127.0.0.1:08080x", "", ":8080", "[::1:8080", "127.0.0.1:0"})
    EXPECT_FALSE(policy.host_allowed(host)) << host;
}

TEST(HostPolicy, PortEightyMayBeLeftOut) {
  const HostPolicy policy("localhost", 80);
  EXPECT_TRUE(policy.host_allowed("localhost"));
  EXPECT_TRUE(policy.host_allowed("127.0.0.1:80"));
  EXPECT_FALSE(policy.host_allowed("localhost:8080"));
}

TEST(HostPolicy, AWildcardServerAcceptsAddressesButNoForeignName) {
  const HostPolicy policy("0.0.0.0", 8080);
  EXPECT_TRUE(policy.host_allowed("192.168.1.5:8080"));
  EXPECT_TRUE(policy.host_allowed("[fe80::1]:8080"));
  EXPECT_TRUE(policy.host_allowed("localhost:8080"));
  EXPECT_FALSE(policy.host_allowed("attacker.example:8080"));  // rebound to a LAN address
  EXPECT_FALSE(policy.host_allowed("192.168.1.5:9090"));
}

TEST(HostPolicy, ANamedServerAcceptsItsName) {
  const HostPolicy policy("192.168.1.5", 8080);
  EXPECT_TRUE(policy.host_allowed("192.168.1.5:8080"));
  EXPECT_FALSE(policy.host_allowed("localhost:8080"));  // not reachable through loopback
  const HostPolicy v6("::1", 8080);
  EXPECT_TRUE(v6.host_allowed("[::1]:8080"));
}

TEST(HostPolicy, OnlyTheSameOriginIsAllowed) {
  const HostPolicy policy("127.0.0.1", 8080);
  EXPECT_TRUE(policy.origin_allowed("http://127.0.0.1:8080", "127.0.0.1:8080"));
  EXPECT_TRUE(policy.origin_allowed("HTTP://LOCALHOST:8080", "localhost:8080"));
  EXPECT_FALSE(policy.origin_allowed("http://example.com", "127.0.0.1:8080"));
  EXPECT_FALSE(policy.origin_allowed("http://localhost:8080", "127.0.0.1:8080"));
  EXPECT_FALSE(policy.origin_allowed("null", "127.0.0.1:8080"));
  EXPECT_FALSE(policy.origin_allowed("https://127.0.0.1:8080", "127.0.0.1:8080"));
  EXPECT_FALSE(policy.origin_allowed("http://127.0.0.1:8080/", "127.0.0.1:8080"));
  EXPECT_FALSE(policy.origin_allowed("http://attacker.example:8080", "attacker.example:8080"));
}

TEST(HostPolicy, DescribesWhatItAccepts) {
  EXPECT_EQ(HostPolicy("127.0.0.1", 8080).describe(), "127.0.0.1:8080, [::1]:8080, localhost:8080");
}

}  // namespace
}  // namespace camruler::server
