#include "camruler/server/log_escape.h"

#include <gtest/gtest.h>

namespace camruler::server {
namespace {

TEST(LogEscape, ControlBytesBackslashesAndNonAsciiAreWrittenAsEscapes) {
  EXPECT_EQ(escape_for_log("/app.js?a=1"), "/app.js?a=1");
  EXPECT_EQ(escape_for_log("/\x1b]0;x\x07\n"), "/\\x1b]0;x\\x07\\x0a");
  EXPECT_EQ(escape_for_log("a\\x1b\r\x7f"), "a\\\\x1b\\x0d\\x7f");
  EXPECT_EQ(escape_for_log("\xc3\xa9\x9b"), "\\xc3\\xa9\\x9b");
  EXPECT_EQ(escape_for_log(std::string("a\0b", 3)), "a\\x00b");
}

TEST(LogEscape, LongTextIsCutAndMarked) {
  EXPECT_EQ(escape_for_log(std::string(600, 'a'), 4), "aaaa...");
  EXPECT_EQ(escape_for_log("abcd", 4), "abcd");
}

}  // namespace
}  // namespace camruler::server
