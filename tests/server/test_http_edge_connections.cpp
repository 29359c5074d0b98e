// HttpEdge on its own, over socket pairs (no port, no cpp-httplib): what a worker is handed, what
// stop() finishes, and many connections at once from several threads.
#include "camruler/server/http_edge.h"
#include "server_test_util.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

namespace camruler::server {
namespace {

const char* kAnswer = "HTTP/1.1 200 OK\r\nContent-Length: 2\r\nConnection: close\r\n\r\nok";

struct Served {
  std::mutex mutex;
  std::vector<std::string> requests;
};

std::unique_ptr<HttpEdge> make_edge(Served& served, std::function<void()> before_answer = {}) {
  HttpEdgeOptions options;
  options.workers = 3;
  auto edge = std::make_unique<HttpEdge>(
      options, HostPolicy("127.0.0.1", 8080),
      [&served, before_answer](ReceivedRequest& request) {
        {
          std::lock_guard lock(served.mutex);
          served.requests.push_back(request.bytes);
        }
        if (before_answer) before_answer();
        write_all(request.fd, kAnswer, std::strlen(kAnswer), std::chrono::seconds(5));
      },
      [](const EdgeRefusal& refusal) {
        return "HTTP/1.1 " + std::to_string(refusal.status) + " X\r\nConnection: close\r\n\r\n" +
               refusal.code;
      },
      HttpEdge::Log());
  edge->start();
  return edge;
}

// The client's end of a connection whose other end the edge adopts.
int connect_pair(HttpEdge& edge) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM, 0, fds) != 0) return -1;
  timeval tv{20, 0};
  ::setsockopt(fds[0], SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  edge.adopt(fds[1]);
  return fds[0];
}

std::string exchange(int fd, const std::string& request) {
  [[maybe_unused]] ssize_t n = ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  std::string answer = testing::read_until_closed(fd);
  ::close(fd);
  return answer;
}

TEST(HttpEdgeConnections, AWorkerGetsTheParsedHeadAndExactlyTheBody) {
  Served served;
  auto edge = make_edge(served);
  const std::string answer =
      exchange(connect_pair(*edge),
               "POST /api/measure HTTP/1.1\r\nHOST:   127.0.0.1:8080 \r\nExpect: 100-continue\r\n"
               "Content-Length: 3\r\n\r\nabcGET /second HTTP/1.1\r\n\r\n");
  EXPECT_NE(answer.find("HTTP/1.1 200 OK"), std::string::npos) << answer;
  edge->stop();
  ASSERT_EQ(served.requests.size(), 1u);
  EXPECT_EQ(served.requests[0],
            "POST /api/measure HTTP/1.1\r\nhost: 127.0.0.1:8080\r\ncontent-length: 3\r\n\r\nabc");
}

TEST(HttpEdgeConnections, RefusalsNeverReachAWorker) {
  Served served;
  auto edge = make_edge(served);
  const std::string answer =
      exchange(connect_pair(*edge),
               "POST / HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nTransfer-Encoding: chunked\r\n\r\n");
  EXPECT_EQ(answer, "HTTP/1.1 411 X\r\nConnection: close\r\n\r\nlength_required");
  edge->stop();
  EXPECT_TRUE(served.requests.empty());
}

TEST(HttpEdgeConnections, StopAnswersWhatAWorkerHasAndDropsTheRest) {
  Served served;
  std::promise<void> inside, release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<bool> first{true};
  auto edge = make_edge(served, [&] {
    if (first.exchange(false)) {
      inside.set_value();
      released.wait();
    }
  });
  const int busy = connect_pair(*edge);
  auto answered = std::async(std::launch::async, [&] {
    return exchange(busy, "GET / HTTP/1.1\r\nHost: 127.0.0.1:8080\r\n\r\n");
  });
  inside.get_future().wait();
  const int unfinished = connect_pair(*edge);
  [[maybe_unused]] ssize_t n = ::send(unfinished, "GET / HT", 8, MSG_NOSIGNAL);
  auto stopped = std::async(std::launch::async, [&] { edge->stop(); });
  release.set_value();
  stopped.wait();
  EXPECT_NE(answered.get().find("200 OK"), std::string::npos);
  EXPECT_EQ(exchange(unfinished, ""), "");  // closed unanswered
  EXPECT_EQ(served.requests.size(), 1u);
}

TEST(HttpEdgeConnections, ManyConnectionsFromSeveralThreadsAreAllAnswered) {
  Served served;
  auto edge = make_edge(served);
  std::atomic<int> ok{0};
  std::vector<std::thread> clients;
  for (int t = 0; t < 4; ++t)
    clients.emplace_back([&] {
      for (int i = 0; i < 25; ++i) {
        const std::string answer = exchange(
            connect_pair(*edge), "GET /api/health HTTP/1.1\r\nHost: localhost:8080\r\n\r\n");
        if (answer.find("200 OK") != std::string::npos) ++ok;
      }
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(ok, 100);
  edge->stop();
  EXPECT_EQ(served.requests.size(), 100u);
  EXPECT_EQ(edge->open_connections(), 0);
}

}  // namespace
}  // namespace camruler::server
