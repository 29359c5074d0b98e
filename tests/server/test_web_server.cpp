// The HTTP layer of `camruler serve` against a stand-in measurement: routes, the embedded page,
// every bad-input case of docs/WEB_API.md, the worker pool and clean stops. The real pipeline
// behind the same server is tested in test_measure_api.cpp.
#include "camruler/server/web_server.h"
#include "server_test_util.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <atomic>
#include <future>
#include <mutex>
#include <vector>

namespace camruler::server {
namespace {

using nlohmann::json;
using testing::raw_exchange;
using testing::RunningServer;

std::string tiny_jpeg() {
  cv::Mat image(48, 64, CV_8UC3, cv::Scalar(30, 120, 200));
  std::vector<uchar> bytes;
  cv::imencode(".jpg", image, bytes);
  return {bytes.begin(), bytes.end()};
}

// Echoes what the server handed over, so that tests see exactly what passed the checks.
ApiReply echo(const Upload& upload) {
  return {200,
          {{"name", upload.name},
           {"mime", upload.mime},
           {"bytes", upload.bytes.size()},
           {"fields", upload.fields}}};
}

ServerHandlers measuring(UploadHandler handler) {
  ServerHandlers handlers;
  handlers.measure = std::move(handler);
  return handlers;
}

httplib::MultipartFormDataItems form(const std::string& image, const std::string& filename,
                                     std::vector<std::pair<std::string, std::string>> fields = {}) {
  httplib::MultipartFormDataItems items{{"image", image, filename, "image/jpeg"}};
  for (auto& [k, v] : fields) items.push_back({k, v, "", ""});
  return items;
}

json body_of(const httplib::Result& result) {
  return json::parse(result->body);
}

class WebServerTest : public ::testing::Test {
 protected:
  void start(ServerOptions options = {}, ServerHandlers handlers = measuring(echo)) {
    server_ = std::make_unique<RunningServer>(std::move(options), std::move(handlers));
    ASSERT_TRUE(server_->ok());
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_read_timeout(30);
    return c;
  }
  // The request is sent whole and the connection left open (cpp-httplib drops a half-closed
  // one unanswered); it ends with "Connection: close" so that the server closes it.
  // Requests are written with "Host: x"; the server's own address is put there, since the
  // server answers no other.
  std::string raw(const std::string& request, bool half_close = false) {
    return raw_exchange(server_->port(), with_host(request), half_close);
  }
  std::string with_host(std::string request) const {
    const auto at = request.find("\r\nHost: x\r\n");
    if (at != std::string::npos)
      request.replace(at, 9, "\r\nHost: 127.0.0.1:" + std::to_string(server_->port()));
    return request;
  }
  void expect_alive() {
    auto res = client().Get("/api/health");
    ASSERT_TRUE(res) << "the server stopped answering";
    EXPECT_EQ(res->status, 200);
  }
  std::unique_ptr<RunningServer> server_;
};

TEST_F(WebServerTest, HealthReportsVersionModelLimitsAndEndpoints) {
  ServerOptions options;
  options.model_name = "sheet.onnx";
  options.gate = {.workers = 3, .max_waiting = 5};
  start(options);
  auto res = client().Get("/api/health");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json; charset=utf-8");
  const json health = body_of(res);
  EXPECT_EQ(health["status"], "ok");
  EXPECT_EQ(health["version"], CAMRULER_VERSION);
  EXPECT_EQ(health["model"], "sheet.onnx");
  EXPECT_EQ(health["measure_schema"], "camruler.measure/1");
  EXPECT_EQ(health["endpoints"]["measure"], true);
  EXPECT_EQ(health["endpoints"]["locate"], false);
  EXPECT_EQ(health["limits"]["max_upload_bytes"], 50u << 20);
  EXPECT_EQ(health["limits"]["workers"], 3);
  EXPECT_EQ(health["limits"]["max_waiting"], 5);
}

TEST_F(WebServerTest, DefaultsAreLoopbackAndFiftyMegabytes) {
  const ServerOptions defaults;
  EXPECT_EQ(defaults.host, "127.0.0.1");
  EXPECT_EQ(defaults.port, 8080);
  EXPECT_EQ(defaults.max_upload_bytes, 50u * 1024 * 1024);
}

TEST_F(WebServerTest, ServesTheEmbeddedPageWithSafetyHeaders) {
  start();
  auto page = client().Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(page->body.find("camruler"), std::string::npos);
  EXPECT_EQ(page->get_header_value("X-Content-Type-Options"), "nosniff");
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("default-src 'self'"),
            std::string::npos);
  auto same = client().Get("/index.html");
  ASSERT_TRUE(same);
  EXPECT_EQ(same->body, page->body);
  auto script = client().Get("/app.js");
  ASSERT_TRUE(script);
  EXPECT_EQ(script->status, 200);
  EXPECT_EQ(script->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  auto style = client().Get("/app.css");
  ASSERT_TRUE(style);
  EXPECT_EQ(style->get_header_value("Content-Type"), "text/css; charset=utf-8");
}

TEST_F(WebServerTest, NoPathReachesTheFileSystem) {
  start();
  for (const std::string target :
       {"/../../../../etc/passwd", "/%2e%2e/%2e%2e/%2e%2e/etc/passwd", "/..%2f..%2fetc%2fpasswd",
        "//etc/passwd", "/web/index.html", "/index.html/", "/./index.html/../../CMakeLists.txt",
        "/CMakeLists.txt", "/%00index.html", "/app.js%00.png"}) {
    const std::string answer =
        raw("GET " + target + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    EXPECT_NE(answer.find("HTTP/1.1 4"), std::string::npos) << target << ":\n" << answer;
    EXPECT_EQ(answer.find("root:"), std::string::npos) << target;
    EXPECT_EQ(answer.find("cmake_minimum_required"), std::string::npos) << target;
  }
  expect_alive();
}

TEST_F(WebServerTest, UnknownEndpointsAndMethodsAreJsonErrors) {
  start();
  auto missing = client().Get("/api/nothing");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(body_of(missing)["error"]["code"], "not_found");
  auto get_measure = client().Get("/api/measure");
  ASSERT_TRUE(get_measure);
  EXPECT_EQ(get_measure->status, 405);
  EXPECT_EQ(get_measure->get_header_value("Allow"), "POST");
  EXPECT_EQ(body_of(get_measure)["error"]["status"], 405);
  auto post_elsewhere = client().Post("/api/other", "x", "text/plain");
  ASSERT_TRUE(post_elsewhere);
  EXPECT_EQ(post_elsewhere->status, 404);
  EXPECT_FALSE(body_of(post_elsewhere)["error"]["message"].get<std::string>().empty());
}

TEST_F(WebServerTest, MultipartUploadPassesBytesFieldsAndASafeName) {
  start();
  const std::string jpeg = tiny_jpeg();
  auto res = client().Post("/api/measure", form(jpeg, "../../secret/dir/My photo (1).jpg",
                                                {{"reference", "letter"}, {"units", "in"}}));
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const json echoed = body_of(res);
  EXPECT_EQ(echoed["name"], "My photo _1_.jpg");
  EXPECT_EQ(echoed["mime"], "image/jpeg");
  EXPECT_EQ(echoed["bytes"], jpeg.size());
  EXPECT_EQ(echoed["fields"]["reference"], "letter");
  EXPECT_EQ(echoed["fields"]["units"], "in");
}

TEST_F(WebServerTest, RawImageBodyTakesOptionsFromTheQuery) {
  start();
  const std::string jpeg = tiny_jpeg();
  auto res =
      client().Post("/api/measure?reference=card&name=C:%5Cphotos%5Ckey.jpg", jpeg, "image/jpeg");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const json echoed = body_of(res);
  EXPECT_EQ(echoed["name"], "key.jpg");
  EXPECT_EQ(echoed["fields"]["reference"], "card");
  EXPECT_EQ(echoed["bytes"], jpeg.size());
}

TEST_F(WebServerTest, OnlyImagesAreAccepted) {
  start();
  auto text = client().Post("/api/measure", form("hello, this is not a photo", "notes.jpg"));
  ASSERT_TRUE(text);
  EXPECT_EQ(text->status, 415);
  EXPECT_EQ(body_of(text)["error"]["code"], "unsupported_media_type");
  auto pdf = client().Post("/api/measure", form("%PDF-1.7\n...", "scan.pdf"));
  ASSERT_TRUE(pdf);
  EXPECT_EQ(pdf->status, 415);
  auto raw_text = client().Post("/api/measure", "x=1", "application/x-www-form-urlencoded");
  ASSERT_TRUE(raw_text);
  EXPECT_EQ(raw_text->status, 415);
  auto raw_not_image = client().Post("/api/measure", "GIF89a-but-not-really", "image/gif");
  ASSERT_TRUE(raw_not_image);
  EXPECT_EQ(raw_not_image->status, 415);
}

TEST_F(WebServerTest, EmptyMissingAndDuplicateImagesAreBadRequests) {
  start();
  auto empty = client().Post("/api/measure", form("", "empty.jpg"));
  ASSERT_TRUE(empty);
  EXPECT_EQ(empty->status, 400);
  EXPECT_EQ(body_of(empty)["error"]["code"], "empty_upload");
  httplib::MultipartFormDataItems no_image{{"reference", "a4", "", ""}};
  auto missing = client().Post("/api/measure", no_image);
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 400);
  EXPECT_EQ(body_of(missing)["error"]["code"], "missing_image");
  auto two = form(tiny_jpeg(), "a.jpg");
  two.push_back({"image", tiny_jpeg(), "b.jpg", "image/jpeg"});
  auto duplicate = client().Post("/api/measure", two);
  ASSERT_TRUE(duplicate);
  EXPECT_EQ(duplicate->status, 400);
  auto long_field = client().Post(
      "/api/measure", form(tiny_jpeg(), "a.jpg", {{"reference", std::string(300, 'x')}}));
  ASSERT_TRUE(long_field);
  EXPECT_EQ(long_field->status, 400);
  EXPECT_EQ(body_of(long_field)["error"]["code"], "bad_field");
}

TEST_F(WebServerTest, OversizedUploadsGet413AsJson) {
  start();  // the default 50 MB limit
  const std::string head =
      "POST /api/measure HTTP/1.1\r\nHost: x\r\nContent-Type: image/jpeg\r\nContent-Length: " +
      std::to_string((50u << 20) + 1) + "\r\nConnection: close\r\n";
  // Announced size over the limit: cpp-httplib reads the body into nothing (no memory kept),
  // then answers 413.
  const std::string answer = raw(head + "\r\n" + std::string((50u << 20) + 1, 'x'));
  EXPECT_NE(answer.find("HTTP/1.1 413"), std::string::npos) << answer;
  EXPECT_NE(answer.find("\"payload_too_large\""), std::string::npos) << answer;
  // A client asking first (Expect: 100-continue, as curl does) is told without sending it.
  const std::string expect = raw(head + "Expect: 100-continue\r\n\r\n", false);
  EXPECT_NE(expect.find("HTTP/1.1 413"), std::string::npos) << expect;
  expect_alive();
}

TEST_F(WebServerTest, OversizedMultipartFromARealClientIsRefused) {
  ServerOptions options;
  options.max_upload_bytes = 1u << 20;
  start(options);
  std::string big = tiny_jpeg();
  big.resize(2u << 20, '\0');
  auto res = client().Post("/api/measure", form(big, "big.jpg"));
  // The server refuses without reading the body; the client may see the 413 or, if it was still
  // sending, a closed connection. Either way nothing was measured and the server lives on.
  if (res) {
    EXPECT_EQ(res->status, 413);
    EXPECT_EQ(body_of(res)["error"]["code"], "payload_too_large");
  }
  expect_alive();
  // Under the limit still works.
  auto fine = client().Post("/api/measure", form(tiny_jpeg(), "small.jpg"));
  ASSERT_TRUE(fine);
  EXPECT_EQ(fine->status, 200);
}

TEST_F(WebServerTest, MalformedMultipartBodiesAreBadRequests) {
  start();
  auto request = [](const std::string& content_type, const std::string& body) {
    return "POST /api/measure HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: " +
           content_type + "\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"multipart/form-data", "--x\r\nno boundary in the header\r\n--x--\r\n"},
      {"multipart/form-data; boundary=abc", "complete garbage without any boundary"},
      {"multipart/form-data; boundary=abc",
       "--abc\r\nContent-Disposition: form-data; name=\"image\"; "
       "filename=\"a.jpg\"\r\n\r\n\xFF\xD8\xFF"},
      {"multipart/form-data; boundary=abc", "--abc\r\nGarbage-Header\r\n\r\nxx\r\n--abc--\r\n"},
      {"multipart/form-data; boundary=abc", "--abc--\r\n"},
  };
  for (const auto& [type, body] : cases) {
    const std::string answer = raw(request(type, body));
    EXPECT_NE(answer.find("HTTP/1.1 400"), std::string::npos) << type << " / " << body << ":\n"
                                                              << answer;
  }
  expect_alive();
}

TEST_F(WebServerTest, TruncatedUploadsDoNotHurtTheServer) {
  ServerOptions options;
  options.read_timeout = std::chrono::seconds(1);
  start(options);
  const std::string jpeg = tiny_jpeg();
  const std::string head =
      "POST /api/measure HTTP/1.1\r\nHost: x\r\nContent-Type: image/jpeg\r\n"
      "Content-Length: 100000\r\n\r\n";
  // The client gives up half-way and closes: no measurement, no answer that pretends otherwise.
  const std::string closed = raw(head + jpeg.substr(0, jpeg.size() / 2), true);
  EXPECT_EQ(closed.find("HTTP/1.1 200"), std::string::npos) << closed;
  // The client stalls with the connection open: dropped after the read timeout.
  const std::string stalled =
      raw_exchange(server_->port(), with_host(head + jpeg.substr(0, 100)), false, 15);
  EXPECT_EQ(stalled.find("HTTP/1.1 200"), std::string::npos) << stalled;
  expect_alive();
  // A complete upload whose JPEG itself is cut short reaches the handler (the decoder says why).
  auto cut = client().Post("/api/measure", jpeg.substr(0, jpeg.size() / 2), "image/jpeg");
  ASSERT_TRUE(cut);
  EXPECT_EQ(cut->status, 200);
}

TEST_F(WebServerTest, LocateWithoutTheCapabilityIs501WithASentence) {
  start();
  auto res = client().Post("/api/locate", form(tiny_jpeg(), "board.jpg"));
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 501);
  EXPECT_EQ(body_of(res)["error"]["code"], "not_implemented");
  EXPECT_NE(body_of(res)["error"]["message"].get<std::string>().find("not available"),
            std::string::npos);
}

TEST_F(WebServerTest, AHandlerExceptionIsA500AndTheServerLivesOn) {
  start({}, measuring([](const Upload&) -> ApiReply { throw std::runtime_error("boom"); }));
  auto res = client().Post("/api/measure", form(tiny_jpeg(), "a.jpg"));
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 500);
  EXPECT_EQ(body_of(res)["error"]["code"], "internal_error");
  expect_alive();
}

TEST_F(WebServerTest, ConcurrentRequestsAllSucceedWithinTheWorkerBound) {
  std::atomic<int> inside{0}, most_inside{0};
  ServerOptions options;
  options.gate = {.workers = 2, .max_waiting = 16};
  start(options, measuring([&](const Upload& upload) {
          const int now = ++inside;
          int seen = most_inside.load();
          while (now > seen && !most_inside.compare_exchange_weak(seen, now)) {
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
          --inside;
          return echo(upload);
        }));
  const std::string jpeg = tiny_jpeg();
  std::vector<std::future<int>> results;
  for (int i = 0; i < 12; ++i)
    results.push_back(std::async(std::launch::async, [&, i] {
      std::string name = std::to_string(i);
      name += ".jpg";
      auto res = client().Post("/api/measure", form(jpeg, name));
      return res ? res->status : -1;
    }));
  for (auto& r : results) EXPECT_EQ(r.get(), 200);
  EXPECT_LE(most_inside.load(), 2);
  EXPECT_GE(most_inside.load(), 1);
}

TEST_F(WebServerTest, ABurstBeyondTheQueueIsTurnedAwayWith503) {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  ServerOptions options;
  options.gate = {.workers = 1, .max_waiting = 1};
  start(options, measuring([released](const Upload& upload) {
          released.wait();
          return echo(upload);
        }));
  const std::string jpeg = tiny_jpeg();
  auto post = [&] {
    auto res = client().Post("/api/measure", form(jpeg, "a.jpg"));
    return res ? res->status : -1;
  };
  auto load = [&](const char* what) {
    return body_of(client().Get("/api/health"))["load"][what].get<int>();
  };
  auto first = std::async(std::launch::async, post);
  while (load("running") < 1) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  auto second = std::async(std::launch::async, post);
  while (load("waiting") < 1) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  auto third = client().Post("/api/measure", form(jpeg, "c.jpg"));
  ASSERT_TRUE(third);
  EXPECT_EQ(third->status, 503);
  EXPECT_EQ(third->get_header_value("Retry-After"), "5");
  EXPECT_EQ(body_of(third)["error"]["code"], "busy");
  release.set_value();
  EXPECT_EQ(first.get(), 200);
  EXPECT_EQ(second.get(), 200);
}

TEST_F(WebServerTest, AWaitLongerThanTheQueueTimeoutIs503) {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  ServerOptions options;
  options.gate = {.workers = 1, .max_waiting = 4};
  options.queue_timeout = std::chrono::seconds(1);
  start(options, measuring([released](const Upload& upload) {
          released.wait();
          return echo(upload);
        }));
  const std::string jpeg = tiny_jpeg();
  auto first = std::async(std::launch::async, [&] {
    auto res = client().Post("/api/measure", form(jpeg, "a.jpg"));
    return res ? res->status : -1;
  });
  while (body_of(client().Get("/api/health"))["load"]["running"] < 1)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  auto second = client().Post("/api/measure", form(jpeg, "b.jpg"));
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 503);
  release.set_value();
  EXPECT_EQ(first.get(), 200);
}

TEST(WebServerLifecycle, StopRightAfterStartIsNotLost) {
  for (int i = 0; i < 20; ++i) {
    testing::RunningServer server({}, {});
    ASSERT_TRUE(server.ok());
    server.stop();  // joins the serving thread: a lost stop would hang here
  }
}

TEST(WebServerLifecycle, ABusyPortIsASentence) {
  testing::RunningServer first({}, {});
  ASSERT_TRUE(first.ok());
  ServerOptions options;
  options.port = first.port();
  WebServer second(options, {});
  auto error = second.bind();
  ASSERT_TRUE(error);
  EXPECT_NE(error->find("--port"), std::string::npos);
}

}  // namespace
}  // namespace camruler::server
