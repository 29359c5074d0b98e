#include "camruler/io/mot_io.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace camruler::io {
namespace {

std::string error_of(const std::string& text) {
  auto r = parse_mot_text(text, "det.txt");
  const auto* e = std::get_if<MotReadError>(&r);
  return e ? e->message : "";
}

TEST(MotIo, ParsesDetectionsAndGroundTruthForms) {
  auto r = parse_mot_text(
      "# comment\n1,-1,794.27,247.59,71.245,174.88,4.56,-1,-1,-1\n\n"
      "2, 3, 10, 20, 30, 40\r\n3 4 1 2 3 4 1 1 0.75\n",
      "x");
  ASSERT_TRUE(std::holds_alternative<std::vector<MotRecord>>(r)) << std::get<1>(r).message;
  const auto& v = std::get<0>(r);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].frame, 1);
  EXPECT_EQ(v[0].id, -1);
  EXPECT_DOUBLE_EQ(v[0].box_in_image.width, 71.245);
  EXPECT_DOUBLE_EQ(v[0].score, 4.56);
  EXPECT_EQ(v[1].id, 3);
  EXPECT_DOUBLE_EQ(v[1].score, 1);  // absent column 7
  EXPECT_DOUBLE_EQ(v[2].extra[1], 0.75);
}

TEST(MotIo, CorruptFilesGiveLineAndReason) {
  EXPECT_EQ(error_of("1,2,3,4,5,6\n1,2,3,4,5\n"),
            "det.txt:2: has 5 columns; a MOT line needs at least 6 (frame,id,bb_left,bb_top,"
            "bb_width,bb_height).");
  EXPECT_EQ(error_of("1,2,abc,4,5,6\n"), "det.txt:1: column 3 (bb_left) is 'abc', not a number.");
  EXPECT_EQ(error_of("0,2,3,4,5,6\n"),
            "det.txt:1: column 1 (frame) is '0'; frames are integers from 1.");
  EXPECT_EQ(error_of("1.5,2,3,4,5,6\n"),
            "det.txt:1: column 1 (frame) is '1.5'; frames are integers from 1.");
  EXPECT_EQ(error_of("1,2,3,4,-5,6\n"),
            "det.txt:1: column 5 (bb_width) is '-5'; must not be "
            "negative.");
  EXPECT_EQ(error_of("1,2,3,4,5,nan\n"),
            "det.txt:1: column 6 (bb_height) is 'nan', not a finite number.");
  EXPECT_EQ(error_of("1,2,3,,5,6\n"), "det.txt:1: column 4 (bb_top) is empty.");
  EXPECT_EQ(error_of("1,2,3,4,5,6,7,8,9,10,11\n"),
            "det.txt:1: has 11 columns; at most 10 are allowed.");
  EXPECT_EQ(error_of(std::string("1,2,3,4,5,6\n\x89PNG\0\0", 18)),
            "det.txt:2: contains a NUL byte; this is not a MOT text file.");
  EXPECT_EQ(error_of("1,2.5,3,4,5,6\n"),
            "det.txt:1: column 2 (id) is '2.5'; an id is an integer (-1 for none).");
}

TEST(MotIo, WriteThenReadRoundTrips) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "camruler_mot_io_test.txt").string();
  MotRecord a;
  a.frame = 7;
  a.id = 3;
  a.box_in_image = {1.25, 2.5, 30, 40.75};
  a.score = 0.875;
  ASSERT_FALSE(write_mot_file(path, {a}));
  auto r = read_mot_file(path);
  ASSERT_TRUE(std::holds_alternative<std::vector<MotRecord>>(r));
  const auto& v = std::get<0>(r);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].frame, 7);
  EXPECT_EQ(v[0].id, 3);
  EXPECT_DOUBLE_EQ(v[0].box_in_image.x, 1.25);
  EXPECT_DOUBLE_EQ(v[0].box_in_image.height, 40.75);
  EXPECT_DOUBLE_EQ(v[0].score, 0.875);
  EXPECT_EQ(format_mot({a}), "7,3,1.25,2.50,30.00,40.75,0.875,-1,-1,-1\n");
  std::filesystem::remove(path);
  auto missing = read_mot_file(path);
  ASSERT_TRUE(std::holds_alternative<MotReadError>(missing));
  EXPECT_NE(std::get<1>(missing).message.find("cannot be opened"), std::string::npos);
}

}  // namespace
}  // namespace camruler::io
