#include "camruler/server/http_edge.h"

#include "camruler/server/log_escape.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <variant>
#include <vector>

namespace camruler::server {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kReadChunk = 64 * 1024;

void address_of(const sockaddr_storage& addr, std::string& ip, int& port) {
  char text[INET6_ADDRSTRLEN] = "";
  if (addr.ss_family == AF_INET) {
    const auto& v4 = reinterpret_cast<const sockaddr_in&>(addr);
    ::inet_ntop(AF_INET, &v4.sin_addr, text, sizeof text);
    port = ntohs(v4.sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto& v6 = reinterpret_cast<const sockaddr_in6&>(addr);
    ::inet_ntop(AF_INET6, &v6.sin6_addr, text, sizeof text);
    port = ntohs(v6.sin6_port);
  }
  ip = text;
}

std::string request_line_for_log(const std::string& bytes) {
  const auto end = bytes.find("\r\n");
  return escape_for_log(std::string_view(bytes).substr(0, std::min<std::size_t>(end, 200)));
}

}  // namespace

bool write_all(int fd, const char* data, std::size_t size, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (size > 0) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
    if (n > 0) {
      data += n;
      size -= std::size_t(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return false;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return false;
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, int(std::min<long long>(left, 1000))) < 0 && errno != EINTR) return false;
  }
  return true;
}

struct HttpEdge::Impl {
  // kHead: the request line and headers are arriving. kBody: the declared body is arriving.
  // kLinger: answered or refused; what the client still sends is read and dropped until it
  // closes, so that closing does not reset the connection before the answer has been read.
  enum class Phase { kHead, kBody, kLinger };
  struct Connection {
    int fd = -1;
    std::string peer_ip, local_ip;
    int peer_port = 0, local_port = 0;
    Phase phase = Phase::kHead;
    std::string bytes;
    std::size_t head_end = 0;
    std::uint64_t content_length = 0;
    std::size_t reserved = 0;  // of max_buffered_bytes: the whole request, from its head on
    Clock::time_point deadline, last_byte, body_start;
  };
  struct Handback {
    int fd;
    std::string peer_ip;
  };

  HttpEdgeOptions options;
  HostPolicy policy;
  Serve serve;
  Render render;
  Log log;

  int wake_fd = -1;
  std::thread edge_thread;
  std::vector<std::thread> workers;

  std::mutex mutex;  // guards the hand-over lists and the flags below
  std::vector<int> adopted;
  std::vector<Handback> handed_back;
  bool stopping = false;
  bool edge_gone = false;

  std::mutex ready_mutex;
  std::condition_variable ready_cv;
  std::deque<ReceivedRequest> ready;
  bool workers_stop = false;

  std::atomic<std::size_t> buffered{0};  // reserved by requests being received or answered
  std::atomic<int> open{0};

  // Edge thread only.
  std::vector<Connection> connections;
  std::map<std::string, int> per_client;

  Impl(HttpEdgeOptions o, HostPolicy p, Serve s, Render r, Log l)
      : options(std::move(o)),
        policy(std::move(p)),
        serve(std::move(s)),
        render(std::move(r)),
        log(std::move(l)) {}

  void wake() {
    const uint64_t one = 1;
    [[maybe_unused]] ssize_t n = ::write(wake_fd, &one, sizeof one);
  }

  void edge_loop();
  void take_new_connections(Clock::time_point now);
  bool on_readable(Connection& c, Clock::time_point now);  // false: the connection is gone
  bool on_head_complete(Connection& c, std::size_t head_end, Clock::time_point now);
  bool dispatch_if_complete(Connection& c);
  void refuse(Connection& c, const EdgeRefusal& refusal, Clock::time_point now);
  void close_connection(Connection& c);
  int poll_timeout_ms(Clock::time_point now) const;
  // When `bytes` of c's body are due at the slowest accepted rate.
  Clock::time_point body_due(const Connection& c, std::size_t bytes) const {
    const std::chrono::duration<double> at_rate(double(bytes) / options.min_upload_rate);
    return c.body_start + options.body_grace + std::chrono::duration_cast<Clock::duration>(at_rate);
  }
  void expire(Connection& c, Clock::time_point now);
  void worker_loop();
  void hand_back(int fd, const std::string& peer_ip);
};

void HttpEdge::Impl::close_connection(Connection& c) {
  if (c.fd < 0) return;
  ::close(c.fd);
  c.fd = -1;
  buffered -= c.reserved;
  c.reserved = 0;
  c.bytes.clear();
  if (--per_client[c.peer_ip] <= 0) per_client.erase(c.peer_ip);
  --open;
}

void HttpEdge::Impl::refuse(Connection& c, const EdgeRefusal& refusal, Clock::time_point now) {
  if (log)
    log(c.peer_ip + " " + (c.bytes.empty() ? std::string("-") : request_line_for_log(c.bytes)) +
        " " + std::to_string(refusal.status) + " " + refusal.code + " (refused before reading)");
  const std::string response = render(refusal);
  // The socket's send buffer is empty at this point: a short answer goes out at once or not at all.
  [[maybe_unused]] ssize_t n = ::send(c.fd, response.data(), response.size(), MSG_NOSIGNAL);
  ::shutdown(c.fd, SHUT_WR);
  buffered -= c.reserved;
  c.reserved = 0;
  c.bytes.clear();
  c.bytes.shrink_to_fit();
  c.phase = Phase::kLinger;
  c.deadline = now + options.linger;
}

void HttpEdge::Impl::take_new_connections(Clock::time_point now) {
  std::vector<int> fds;
  std::vector<Handback> back;
  {
    std::lock_guard lock(mutex);
    fds.swap(adopted);
    back.swap(handed_back);
  }
  for (const Handback& h : back) {
    Connection c;
    c.fd = h.fd;
    c.peer_ip = h.peer_ip;
    c.phase = Phase::kLinger;
    c.deadline = now + options.linger;
    connections.push_back(std::move(c));
  }
  for (const int fd : fds) {
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    Connection c;
    c.fd = fd;
    sockaddr_storage addr{};
    socklen_t length = sizeof addr;
    if (::getpeername(fd, reinterpret_cast<sockaddr*>(&addr), &length) == 0)
      address_of(addr, c.peer_ip, c.peer_port);
    length = sizeof addr;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &length) == 0)
      address_of(addr, c.local_ip, c.local_port);
    c.deadline = now + options.head_timeout;
    c.last_byte = now;
    ++open;
    const int from_client = ++per_client[c.peer_ip];
    connections.push_back(std::move(c));
    if (open > options.max_connections || from_client > options.max_connections_per_client)
      refuse(connections.back(),
             {503, "busy", "Too many connections are open; try again in a few seconds."}, now);
  }
}

bool HttpEdge::Impl::dispatch_if_complete(Connection& c) {
  const std::uint64_t have = c.bytes.size() - c.head_end;
  if (have < c.content_length) return true;
  // One request per connection: whatever follows its body is not read.
  c.bytes.resize(c.head_end + std::size_t(c.content_length));
  ReceivedRequest request{c.fd,        std::move(c.bytes), c.peer_ip,
                          c.peer_port, c.local_ip,         c.local_port};
  c.fd = -1;  // now the worker's (still counted for its client until it comes back)
  c.bytes.clear();
  {
    std::lock_guard lock(ready_mutex);
    ready.push_back(std::move(request));
  }
  ready_cv.notify_one();
  return false;
}

bool HttpEdge::Impl::on_head_complete(Connection& c, std::size_t head_end, Clock::time_point now) {
  auto parsed = parse_request_head(std::string_view(c.bytes).substr(0, head_end), options.limits);
  if (auto* refusal = std::get_if<EdgeRefusal>(&parsed)) {
    refuse(c, *refusal, now);
    return true;
  }
  const RequestHead& head = std::get<RequestHead>(parsed);
  if (auto refusal = admit_request(head, policy)) {
    refuse(c, *refusal, now);
    return true;
  }
  const auto expect = head.header("expect");
  if (expect && ascii_lower(*expect) != "100-continue") {
    refuse(c, {417, "expectation_failed", "Only Expect: 100-continue is understood."}, now);
    return true;
  }
  std::string rebuilt = rebuild_request_head(head);
  // The whole request is reserved at once, so that uploads received side by side can never
  // fill memory between them and wait for each other.
  const std::size_t reserve = rebuilt.size() + std::size_t(head.content_length);
  if (buffered + reserve > options.max_buffered_bytes) {
    refuse(c, {503, "busy", "The server is receiving other uploads; try again in a few seconds."},
           now);
    return true;
  }
  buffered += reserve;
  c.reserved = reserve;
  c.bytes.replace(0, head_end, rebuilt);
  c.head_end = rebuilt.size();
  c.content_length = head.content_length;
  c.phase = Phase::kBody;
  c.body_start = now;
  c.deadline = body_due(c, std::size_t(c.content_length));
  if (expect && c.bytes.size() == c.head_end && c.content_length > 0) {
    const std::string_view go = "HTTP/1.1 100 Continue\r\n\r\n";
    [[maybe_unused]] ssize_t n = ::send(c.fd, go.data(), go.size(), MSG_NOSIGNAL);
  }
  return dispatch_if_complete(c);
}

bool HttpEdge::Impl::on_readable(Connection& c, Clock::time_point now) {
  char chunk[kReadChunk];
  std::size_t want = kReadChunk;
  if (c.phase == Phase::kBody)
    want =
        std::size_t(std::min<std::uint64_t>(want, c.head_end + c.content_length - c.bytes.size()));
  const ssize_t n = ::recv(c.fd, chunk, std::max<std::size_t>(want, 1), 0);
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return true;
  if (n <= 0) {  // the client has gone (or reset): nobody to answer
    close_connection(c);
    return false;
  }
  if (c.phase == Phase::kLinger) return true;
  c.last_byte = now;
  const std::size_t before = c.bytes.size();
  c.bytes.append(chunk, std::size_t(n));
  if (c.phase == Phase::kBody) return dispatch_if_complete(c);
  // Only the new bytes (and the three before them) can complete the terminator.
  const std::size_t from = before < 3 ? 0 : before - 3;
  if (auto end = find_head_end(std::string_view(c.bytes).substr(from)))
    return on_head_complete(c, from + *end, now);
  if (auto refusal = check_partial_head(c.bytes, options.limits)) refuse(c, *refusal, now);
  return true;
}

void HttpEdge::Impl::expire(Connection& c, Clock::time_point now) {
  if (c.phase == Phase::kLinger) {
    if (now >= c.deadline) close_connection(c);
    return;
  }
  // A body must keep up, on average, the slowest accepted rate: holding a reservation while
  // sending a byte now and then is refused as early as a stall.
  const bool behind = c.phase == Phase::kBody && now > body_due(c, c.bytes.size() - c.head_end);
  if (now >= c.deadline || behind || now >= c.last_byte + options.stall_timeout)
    refuse(c,
           {408, "request_timeout",
            "The request did not arrive in time; send it again (whole, without pauses)."},
           now);
}

int HttpEdge::Impl::poll_timeout_ms(Clock::time_point now) const {
  Clock::time_point next = now + std::chrono::seconds(1);
  for (const Connection& c : connections) {
    next = std::min(next, c.deadline);
    if (c.phase != Phase::kLinger) next = std::min(next, c.last_byte + options.stall_timeout);
  }
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(next - now).count();
  return int(std::clamp<long long>(ms + 1, 0, 1000));
}

void HttpEdge::Impl::edge_loop() {
  std::vector<pollfd> polled;
  for (;;) {
    {
      std::lock_guard lock(mutex);
      if (stopping) break;
    }
    take_new_connections(Clock::now());
    polled.assign(1, pollfd{wake_fd, POLLIN, 0});
    for (const Connection& c : connections) polled.push_back(pollfd{c.fd, POLLIN, 0});
    ::poll(polled.data(), polled.size(), poll_timeout_ms(Clock::now()));
    if (polled[0].revents & POLLIN) {
      uint64_t count = 0;
      [[maybe_unused]] ssize_t n = ::read(wake_fd, &count, sizeof count);
    }
    const Clock::time_point now = Clock::now();
    std::vector<Connection> kept;
    kept.reserve(connections.size());
    for (std::size_t i = 0; i < connections.size(); ++i) {
      Connection& c = connections[i];
      bool alive = true;
      if (polled[i + 1].revents & (POLLIN | POLLHUP | POLLERR)) alive = on_readable(c, now);
      if (alive) expire(c, now);
      if (c.fd >= 0) kept.push_back(std::move(c));
    }
    connections.swap(kept);
  }
  for (Connection& c : connections) close_connection(c);
  connections.clear();
  std::lock_guard lock(mutex);
  for (const int fd : adopted) ::close(fd);
  for (const Handback& h : handed_back) ::close(h.fd);
  open -= int(handed_back.size());
  adopted.clear();
  handed_back.clear();
  edge_gone = true;
}

void HttpEdge::Impl::hand_back(int fd, const std::string& peer_ip) {
  std::lock_guard lock(mutex);
  if (edge_gone) {
    ::close(fd);
    --open;
    return;
  }
  handed_back.push_back({fd, peer_ip});
  wake();
}

void HttpEdge::Impl::worker_loop() {
  for (;;) {
    ReceivedRequest request;
    {
      std::unique_lock lock(ready_mutex);
      ready_cv.wait(lock, [&] { return workers_stop || !ready.empty(); });
      if (ready.empty()) return;  // stopping, and every handed-over request has been answered
      request = std::move(ready.front());
      ready.pop_front();
    }
    const std::size_t size = request.bytes.size();
    try {
      serve(request);
    } catch (...) {
      // serve() answers its own errors; a failure here only loses this one answer.
    }
    buffered -= size;
    ::shutdown(request.fd, SHUT_WR);
    hand_back(request.fd, request.peer_ip);
  }
}

HttpEdge::HttpEdge(HttpEdgeOptions options, HostPolicy policy, Serve serve, Render render, Log log)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(policy), std::move(serve),
                                   std::move(render), std::move(log))) {
  impl_->wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
}

HttpEdge::~HttpEdge() {
  stop();
  if (impl_->wake_fd >= 0) ::close(impl_->wake_fd);
}

void HttpEdge::start() {
  Impl& d = *impl_;
  if (d.edge_thread.joinable()) return;
  d.stopping = false;
  d.edge_gone = false;
  d.workers_stop = false;
  for (int i = 0; i < std::max(1, d.options.workers); ++i)
    d.workers.emplace_back([&d] { d.worker_loop(); });
  d.edge_thread = std::thread([&d] { d.edge_loop(); });
}

void HttpEdge::adopt(int fd) {
  std::lock_guard lock(impl_->mutex);
  if (impl_->stopping || impl_->edge_gone || !impl_->edge_thread.joinable()) {
    ::close(fd);
    return;
  }
  impl_->adopted.push_back(fd);
  impl_->wake();
}

void HttpEdge::stop() {
  Impl& d = *impl_;
  {
    std::lock_guard lock(d.mutex);
    d.stopping = true;
    d.wake();
  }
  if (d.edge_thread.joinable()) d.edge_thread.join();
  {
    std::lock_guard lock(d.ready_mutex);
    d.workers_stop = true;
  }
  d.ready_cv.notify_all();
  for (std::thread& t : d.workers) t.join();
  d.workers.clear();
}

int HttpEdge::open_connections() const {
  return impl_->open;
}

}  // namespace camruler::server
