#include "camruler/server/host_policy.h"

#include <arpa/inet.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <optional>

namespace camruler::server {
namespace {

struct Authority {
  std::string name;  // lower case; IPv6 literals keep their brackets
  int port = 80;
};

bool is_ipv4(const std::string& text) {
  in_addr addr{};
  return ::inet_pton(AF_INET, text.c_str(), &addr) == 1;
}

bool is_bracketed_ipv6(const std::string& text) {
  if (text.size() < 3 || text.front() != '[' || text.back() != ']') return false;
  in6_addr addr{};
  return ::inet_pton(AF_INET6, text.substr(1, text.size() - 2).c_str(), &addr) == 1;
}

bool is_name_char(unsigned char c) {
  return std::isalnum(c) || c == '-' || c == '.';
}

std::optional<int> parse_port(std::string_view digits) {
  if (digits.empty() || digits.size() > 5) return std::nullopt;
  int port = 0;
  for (const char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    port = port * 10 + (c - '0');
  }
  if (port < 1 || port > 65535) return std::nullopt;
  return port;
}

// NAME, NAME:PORT, [V6], [V6]:PORT; nullopt for anything else (user info, paths, spaces).
std::optional<Authority> parse_authority(std::string_view text) {
  Authority out;
  std::string_view rest;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    out.name = ascii_lower(text.substr(0, close + 1));
    if (!is_bracketed_ipv6(out.name)) return std::nullopt;
    rest = text.substr(close + 1);
  } else {
    const auto colon = text.find(':');
    out.name = ascii_lower(text.substr(0, colon));
    if (out.name.empty() || !std::all_of(out.name.begin(), out.name.end(),
                                         [](unsigned char c) { return is_name_char(c); }))
      return std::nullopt;
    rest = colon == std::string_view::npos ? std::string_view() : text.substr(colon);
  }
  if (!rest.empty()) {
    if (rest.front() != ':') return std::nullopt;
    const auto port = parse_port(rest.substr(1));
    if (!port) return std::nullopt;
    out.port = *port;
  }
  return out;
}

std::string bracketed(const std::string& host) {
  return host.find(':') != std::string::npos && host.front() != '[' ? "[" + host + "]" : host;
}

bool is_loopback(const std::string& host) {
  if (host == "localhost" || host == "::1" || host == "[::1]") return true;
  in_addr addr{};
  return ::inet_pton(AF_INET, host.c_str(), &addr) == 1 && (ntohl(addr.s_addr) >> 24) == 127;
}

}  // namespace

std::string ascii_lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

HostPolicy::HostPolicy(const std::string& listen_host, int port) : port_(port) {
  const std::string host = ascii_lower(listen_host);
  const bool wildcard = host.empty() || host == "0.0.0.0" || host == "::" || host == "[::]";
  if (wildcard || is_loopback(host)) names_ = {"localhost", "127.0.0.1", "[::1]"};
  if (wildcard) {
    any_ip_literal_ = true;
    std::array<char, 256> name{};
    if (::gethostname(name.data(), name.size() - 1) == 0 && name[0] != '\0') {
      names_.insert(ascii_lower(name.data()));
      names_.insert(ascii_lower(name.data()) + ".local");
    }
  } else {
    names_.insert(bracketed(host));
  }
}

bool HostPolicy::host_allowed(std::string_view host) const {
  const auto authority = parse_authority(host);
  if (!authority || authority->port != port_) return false;
  if (names_.count(authority->name)) return true;
  return any_ip_literal_ && (is_ipv4(authority->name) || is_bracketed_ipv6(authority->name));
}

bool HostPolicy::origin_allowed(std::string_view origin, std::string_view host) const {
  constexpr std::string_view kScheme = "http://";
  if (origin.size() <= kScheme.size() || ascii_lower(origin.substr(0, kScheme.size())) != kScheme)
    return false;
  const auto from = parse_authority(origin.substr(kScheme.size()));
  const auto to = parse_authority(host);
  return from && to && from->name == to->name && from->port == to->port && host_allowed(host);
}

std::string HostPolicy::describe() const {
  std::string out;
  for (const std::string& name : names_) {
    if (!out.empty()) out += ", ";
    out += name + ":" + std::to_string(port_);
  }
  if (any_ip_literal_)
    out += ", or any of this machine's IP addresses with port " + std::to_string(port_);
  return out;
}

}  // namespace camruler::server
