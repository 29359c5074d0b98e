// The server's in-process request handling (request_head.h's admit_received_request, then
// WebServer::answer_in_memory), and the inputs the server fuzz harness kept (tests/fuzz/server/,
// tests/fuzz/regressions/server/) replayed through it with the real measure and locate handlers.
#include "camruler/server/locate_service.h"
#include "camruler/server/measure_service.h"
#include "camruler/server/request_head.h"
#include "camruler/server/web_server.h"

#include "../fuzz/fuzz_inputs.h"

#include <gtest/gtest.h>

#include <set>

namespace camruler::server {
namespace {

const HostPolicy kPolicy("127.0.0.1", 8080);
const std::string kHost = "Host: 127.0.0.1:8080\r\n";

EdgeRefusal refusal_of(const std::string& bytes) {
  auto admitted = admit_received_request(bytes, {}, kPolicy);
  if (auto* refusal = std::get_if<EdgeRefusal>(&admitted)) return *refusal;
  return {};
}

TEST(AdmitReceivedRequest, HandsOnTheRebuiltHeadAndTheAnnouncedBodyOnly) {
  const std::string bytes = "POST /api/measure HTTP/1.1\r\n" + kHost +
                            "Content-Length: 3\r\nExpect: 100-continue\r\n\r\nabcdef";
  auto admitted = admit_received_request(bytes, {}, kPolicy);
  ASSERT_TRUE(std::holds_alternative<std::string>(admitted));
  EXPECT_EQ(std::get<std::string>(admitted),
            "POST /api/measure HTTP/1.1\r\nhost: 127.0.0.1:8080\r\ncontent-length: 3\r\n\r\nabc");
}

TEST(AdmitReceivedRequest, RefusesAsTheEdgeDoes) {
  EXPECT_EQ(refusal_of("GET / HTTP/1.1\r\n" + kHost).status, 408);  // the head never ends
  EXPECT_EQ(
      refusal_of("POST /api/measure HTTP/1.1\r\n" + kHost + "Content-Length: 9\r\n\r\nab").status,
      408);
  EXPECT_EQ(refusal_of("GET / HTTP/1.1\r\nHost: evil.example\r\n\r\n").status, 403);
  EXPECT_EQ(refusal_of("GET / HTTP/1.1\r\n" + kHost + "Expect: later\r\n\r\n").status, 417);
  EXPECT_EQ(refusal_of("GET /" + std::string(5000, 'a') + " HTTP/1.1\r\n" + kHost + "\r\n").status,
            414);
  EXPECT_EQ(
      refusal_of("POST /api/measure HTTP/1.1\r\n" + kHost + "Transfer-Encoding: chunked\r\n\r\n")
          .status,
      411);
}

ServerOptions loopback_options() {
  ServerOptions options;
  options.host = "127.0.0.1";
  options.port = 8080;
  return options;
}

TEST(AnswerInMemory, AnswersTheRoutesWithoutASocket) {
  WebServer server(loopback_options(), {});
  const std::string health =
      server.answer_in_memory("GET /api/health HTTP/1.1\r\n" + kHost + "\r\n");
  EXPECT_EQ(health.rfind("HTTP/1.1 200 ", 0), 0u) << health;
  EXPECT_NE(health.find("\"status\":\"ok\""), std::string::npos) << health;
  const std::string measure = server.answer_in_memory("POST /api/measure HTTP/1.1\r\n" + kHost +
                                                      "Content-Length: 0\r\n\r\n");
  EXPECT_EQ(measure.rfind("HTTP/1.1 501 ", 0), 0u) << measure;
}

TEST(ServerFuzzInputs, EveryKeptInputGetsADocumentedAnswer) {
  const std::set<int> documented = {200, 206, 400, 403, 404, 405, 408, 411, 413,
                                    414, 415, 416, 417, 422, 431, 501, 503, 505};
  // Small decode limits keep the replay fast: the pipeline runs on what fits, the rest is a 413.
  MeasureServiceOptions measure;
  measure.max_megapixels = 0.05;
  LocateServiceOptions locate;
  locate.max_megapixels = 0.05;
  ServerHandlers handlers;
  handlers.measure = make_measure_handler(measure);
  handlers.locate = make_locate_handler(locate);
  WebServer server(loopback_options(), handlers);
  const auto inputs = camruler::fuzz_replay::fuzz_inputs("server");
  ASSERT_FALSE(inputs.empty());
  for (const auto& input : inputs) {
    SCOPED_TRACE(input.string());
    auto admitted =
        admit_received_request(camruler::fuzz_replay::file_contents(input), {}, kPolicy);
    if (auto* refusal = std::get_if<EdgeRefusal>(&admitted)) {
      EXPECT_TRUE(documented.count(refusal->status)) << refusal->status;
      continue;
    }
    const std::string response = server.answer_in_memory(std::get<std::string>(admitted));
    ASSERT_EQ(response.rfind("HTTP/1.1 ", 0), 0u) << response.substr(0, 200);
    EXPECT_TRUE(documented.count(std::stoi(response.substr(9, 3)))) << response.substr(0, 200);
  }
}

}  // namespace
}  // namespace camruler::server
