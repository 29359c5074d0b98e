// The stereo dataset readers: PFM (both byte orders, rows bottom to top, refused when cut short
// or oversized), KITTI frames (labels without DontCare, 3D boxes moved into camera 2), the
// reference CSV round trip and OpenCV's stereo image list.
#include "camruler/io/kitti_object.h"
#include "camruler/io/pfm_image.h"
#include "camruler/io/stereo_image_list.h"
#include "camruler/io/stereo_reference_csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace camruler::io {
namespace {

namespace fs = std::filesystem;

class StereoReaders : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("camruler_stereo_readers_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// A w x h PFM whose pixel (r, c) holds r * 10 + c, stored bottom row first.
void write_pfm(const std::string& path, int w, int h, bool big_endian, int rows_written) {
  std::ofstream out(path, std::ios::binary);
  out << "Pf\n" << w << " " << h << "\n" << (big_endian ? "1.0" : "-1.0") << "\n";
  for (int r = h - 1; r >= h - rows_written; --r)
    for (int c = 0; c < w; ++c) {
      float v = float(r * 10 + c);
      unsigned char b[4];
      std::memcpy(b, &v, 4);
      if (big_endian) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
      out.write(reinterpret_cast<const char*>(b), 4);
    }
}

TEST_F(StereoReaders, PfmReadsBothByteOrdersTopRowFirst) {
  for (bool big : {false, true}) {
    write_pfm(path("d.pfm"), 3, 2, big, 2);
    const auto m = read_pfm(path("d.pfm"));
    ASSERT_TRUE(m) << big;
    ASSERT_EQ(m->size(), cv::Size(3, 2));
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(m->at<float>(r, c), float(r * 10 + c));
  }
}

TEST_F(StereoReaders, APfmCutShortOrLargerThanItsFileIsRefused) {
  write_pfm(path("short.pfm"), 3, 2, false, 1);
  EXPECT_FALSE(read_pfm(path("short.pfm")));
  std::ofstream(path("huge.pfm")) << "Pf\n60000 60000\n-1.0\n0000";
  EXPECT_FALSE(read_pfm(path("huge.pfm")));
  std::ofstream(path("colour.pfm")) << "PF\n1 1\n-1.0\n000000000000";
  EXPECT_FALSE(read_pfm(path("colour.pfm")));
  EXPECT_FALSE(read_pfm(path("missing.pfm")));
}

TEST_F(StereoReaders, KittiFramesSkipDontCareAndMoveBoxesIntoCamera2) {
  fs::create_directories(dir_ / "calib");
  fs::create_directories(dir_ / "label_2");
  std::ofstream(dir_ / "calib" / "000007.txt") << "P0: 700 0 600 0 0 700 180 0 0 0 1 0\n"
                                               << "P2: 700 0 600 45 0 700 180 -0.7 0 0 1 0.005\n"
                                               << "P3: 700 0 600 -330 0 700 180 2.4 0 0 1 0.004\n";
  std::ofstream(dir_ / "label_2" / "000007.txt")
      << "Car 0.00 1 -1.5 500.0 150.0 640.5 230.0 1.5 1.6 3.9 1.0 1.7 12.0 -1.6\n"
      << "DontCare -1 -1 -10 0 0 50 50 -1 -1 -1 -1000 -1000 -1000 -10\n";
  EXPECT_EQ(kitti_frame_ids(dir_.string()), std::vector<std::string>{"000007"});
  std::string why;
  const auto frame = read_kitti_frame(dir_.string(), "000007", &why);
  ASSERT_TRUE(frame) << why;
  ASSERT_EQ(frame->objects.size(), 1u);
  const eval::KittiObjectTruth& car = frame->objects[0];
  EXPECT_EQ(car.type, "Car");
  EXPECT_EQ(car.occluded, 1);
  EXPECT_EQ(car.box_in_left, cv::Rect2d(500, 150, 140.5, 80));
  // t = K^-1 P2(:, 3): ((45 - 600 * 0.005) / 700, (-0.7 - 180 * 0.005) / 700, 0.005).
  EXPECT_NEAR(car.box_in_camera.bottom_centre_in_camera[0], 1.0 + 42.0 / 700, 1e-12);
  EXPECT_NEAR(car.box_in_camera.bottom_centre_in_camera[1], 1.7 - 1.6 / 700, 1e-12);
  EXPECT_NEAR(car.box_in_camera.bottom_centre_in_camera[2], 12.005, 1e-12);
  EXPECT_EQ(car.box_in_camera.length, 3.9);
  EXPECT_NEAR(frame->baseline_m(), (45.0 + 330.0) / 700, 1e-12);
  EXPECT_FALSE(read_kitti_frame(dir_.string(), "000008", &why));
  EXPECT_FALSE(why.empty());
}

TEST_F(StereoReaders, TheReferenceCsvReadsBackWhatWasWritten) {
  stereo::ReferenceRecord r;
  r.sample = {650, 63.4567, 120.25, 90.5, 200, 150};
  r.disparity_paper_px = 63;
  r.match_score = 0.912;
  {
    std::ofstream out(path("ref.csv"));
    write_reference_csv(out, {r, r});
  }
  auto read = read_reference_csv(path("ref.csv"));
  ASSERT_TRUE(std::holds_alternative<std::vector<stereo::ReferenceSample>>(read))
      << std::get<std::string>(read);
  const auto& samples = std::get<std::vector<stereo::ReferenceSample>>(read);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_DOUBLE_EQ(samples[0].distance_mm, 650);
  EXPECT_DOUBLE_EQ(samples[0].disparity_px, 63.4567);
  EXPECT_DOUBLE_EQ(samples[0].box_height_px, 90.5);
  std::ofstream(path("bad.csv")) << "distance_mm,disparity_px\n1,2\n";
  read = read_reference_csv(path("bad.csv"));
  ASSERT_TRUE(std::holds_alternative<std::string>(read));
  EXPECT_NE(std::get<std::string>(read).find("box_width_px"), std::string::npos);
}

TEST_F(StereoReaders, TheStereoImageListPairsNamesRelativeToItsFolder) {
  std::ofstream(path("list.xml")) << "<?xml version=\"1.0\"?>\n<opencv_storage>\n<imagelist>\n"
                                     "l1.jpg r1.jpg /abs/l2.jpg r2.jpg\n</imagelist>\n"
                                     "</opencv_storage>\n";
  auto read = read_stereo_image_list(path("list.xml"));
  ASSERT_TRUE(std::holds_alternative<StereoImageList>(read)) << std::get<std::string>(read);
  const auto& list = std::get<StereoImageList>(read);
  ASSERT_EQ(list.left.size(), 2u);
  EXPECT_EQ(list.left[0], path("l1.jpg"));
  EXPECT_EQ(list.left[1], "/abs/l2.jpg");
  EXPECT_EQ(list.right[1], path("r2.jpg"));
  std::ofstream(path("odd.xml")) << "<?xml version=\"1.0\"?>\n<opencv_storage>\n<imagelist>\n"
                                    "l1.jpg\n</imagelist>\n</opencv_storage>\n";
  EXPECT_TRUE(std::holds_alternative<std::string>(read_stereo_image_list(path("odd.xml"))));
}

}  // namespace
}  // namespace camruler::io
