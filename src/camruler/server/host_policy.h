// Which Host and Origin headers the server answers: only those that name the server itself. A web
// page elsewhere that posts to the server carries its own Origin; a DNS name that an attacker
// rebinds to this machine's address (DNS rebinding) arrives with that name as Host. Both are
// refused, so that a page the user visits cannot drive the server through the browser.
//
//   HostPolicy policy("127.0.0.1", 8080);
//   policy.host_allowed("localhost:8080");                         // true
//   policy.host_allowed("attacker.example:8080");                  // false
//   policy.origin_allowed("http://example.com", "127.0.0.1:8080"); // false
#pragma once

#include <set>
#include <string>
#include <string_view>

namespace camruler::server {

// ASCII lower case, the way header names and host names compare.
std::string ascii_lower(std::string_view text);

class HostPolicy {
 public:
  // `listen_host` as given to --host; `port` the bound port. A loopback address accepts the
  // loopback names (localhost, 127.0.0.1, [::1]); a wildcard (0.0.0.0, ::) also accepts any IP
  // address written as such and this machine's host name (and NAME.local); any other address or
  // name accepts itself.
  HostPolicy(const std::string& listen_host, int port);

  // `host` is a Host header value: NAME, NAME:PORT, [V6] or [V6]:PORT. The port must be the
  // bound one (absent means 80).
  bool host_allowed(std::string_view host) const;
  // `origin` is an Origin header value. Allowed when it is http:// followed by the very authority
  // of the Host header (same origin) and that Host is allowed. "null" and other schemes are not.
  bool origin_allowed(std::string_view origin, std::string_view host) const;

  // For messages: the addresses accepted, e.g. "127.0.0.1:8080, localhost:8080, [::1]:8080".
  std::string describe() const;

 private:
  int port_;
  bool any_ip_literal_ = false;  // a wildcard bind: every interface's address is the server's
  std::set<std::string> names_;  // lower case, IPv6 in brackets
};

}  // namespace camruler::server
