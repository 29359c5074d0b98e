// EXIF focal length: photos written here with libexif (the APP1 segment a phone writes) and
// without EXIF; the pixel focal length follows the diagonal rule exactly.
#include "camruler/io/exif_focal.h"
#include "camruler/synth/scene.h"

#include <gtest/gtest.h>
#include <libexif/exif-data.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace camruler::io {
namespace {

// A small JPEG with an EXIF APP1 segment holding FocalLengthIn35mmFilm (when f35 > 0).
std::vector<uint8_t> jpeg_with_focal(int f35, ExifByteOrder order,
                                     const cv::Mat& image = cv::Mat(60, 80, CV_8UC3,
                                                                    cv::Scalar(40, 90, 160))) {
  std::vector<uint8_t> jpeg;
  cv::imencode(".jpg", image, jpeg);
  ExifData* data = exif_data_new();
  exif_data_set_byte_order(data, order);
  ExifEntry* entry = exif_entry_new();
  exif_content_add_entry(data->ifd[EXIF_IFD_EXIF], entry);
  exif_entry_initialize(entry, EXIF_TAG_FOCAL_LENGTH_IN_35MM_FILM);
  exif_set_short(entry->data, order, ExifShort(f35));
  exif_entry_unref(entry);
  unsigned char* app1 = nullptr;
  unsigned int size = 0;
  exif_data_save_data(data, &app1, &size);  // "Exif\0\0" + TIFF structure
  exif_data_unref(data);
  const std::vector<uint8_t> segment = {0xFF, 0xE1, uint8_t((size + 2) >> 8),
                                        uint8_t((size + 2) & 0xFF)};
  jpeg.insert(jpeg.begin() + 2, app1, app1 + size);  // right after SOI
  jpeg.insert(jpeg.begin() + 2, segment.begin(), segment.end());
  std::free(app1);
  return jpeg;
}

TEST(ExifFocal, TheDiagonalRule) {
  // A 4000x3000 photo at a 26 mm equivalent: 26 * 5000 / 43.2666 px.
  EXPECT_NEAR(focal_px_from_35mm(26, {4000, 3000}), 26 * 5000 / std::hypot(36.0, 24.0), 1e-9);
  // Rotation does not change it.
  EXPECT_DOUBLE_EQ(focal_px_from_35mm(26, {3000, 4000}), focal_px_from_35mm(26, {4000, 3000}));
  // A 3:2 frame is the 35 mm frame: its width in px spans 36 mm.
  EXPECT_NEAR(focal_px_from_35mm(36, {3600, 2400}), 3600, 1e-9);
}

TEST(ExifFocal, ReadsThe35mmEquivalentInBothByteOrders) {
  for (ExifByteOrder order : {EXIF_BYTE_ORDER_INTEL, EXIF_BYTE_ORDER_MOTOROLA}) {
    const auto focal = exif_focal_from_bytes(jpeg_with_focal(27, order), {4032, 3024});
    ASSERT_TRUE(focal);
    EXPECT_EQ(focal->focal_35mm, 27);
    EXPECT_NEAR(focal->focal_px, focal_px_from_35mm(27, {4032, 3024}), 1e-9);
  }
}

TEST(ExifFocal, FromAFileAsFromBytes) {
  const auto path = std::filesystem::temp_directory_path() / "camruler_exif_focal_test.jpg";
  const std::vector<uint8_t> bytes = jpeg_with_focal(24, EXIF_BYTE_ORDER_INTEL);
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  const auto focal = exif_focal_from_file(path.string(), {80, 60});
  std::filesystem::remove(path);
  ASSERT_TRUE(focal);
  EXPECT_EQ(focal->focal_35mm, 24);
  // The decoder still reads the photo with the segment in it.
  EXPECT_FALSE(cv::imdecode(bytes, cv::IMREAD_COLOR).empty());
}

TEST(ExifFocal, NoneWithoutTheTagOrWithoutExif) {
  std::vector<uint8_t> plain;
  cv::imencode(".jpg", cv::Mat(60, 80, CV_8UC3, cv::Scalar(0)), plain);
  EXPECT_FALSE(exif_focal_from_bytes(plain, {80, 60}));
  std::vector<uint8_t> png;
  cv::imencode(".png", cv::Mat(60, 80, CV_8UC3, cv::Scalar(0)), png);
  EXPECT_FALSE(exif_focal_from_bytes(png, {80, 60}));
  EXPECT_FALSE(exif_focal_from_bytes(jpeg_with_focal(0, EXIF_BYTE_ORDER_INTEL), {80, 60}));
  EXPECT_FALSE(exif_focal_from_bytes({}, {80, 60}));
  EXPECT_FALSE(exif_focal_from_file("/nonexistent/photo.jpg", {80, 60}));
  EXPECT_FALSE(exif_focal_from_bytes(jpeg_with_focal(26, EXIF_BYTE_ORDER_INTEL), {0, 0}));
}

// `camruler measure --object-height` takes the focal length from the photo when --focal-px is not
// given, and says so in the notes.
TEST(ExifFocal, MeasureUsesItForTheHeightCorrection) {
  synth::RandomSceneOptions o;
  o.width = 1200;
  o.height = 900;
  synth::SceneSpec spec = synth::random_scene(o, 102);
  spec.supersample = 1;
  const cv::Mat photo = synth::render_scene(spec).bgr;
  const auto dir = std::filesystem::temp_directory_path() / "camruler_exif_measure_test";
  std::filesystem::create_directories(dir);
  const std::vector<uint8_t> bytes = jpeg_with_focal(28, EXIF_BYTE_ORDER_INTEL, photo);
  std::ofstream(dir / "photo.jpg", std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  auto notes_of = [&](const std::string& extra) {
    const std::string cmd = std::string(CAMRULER_BINARY) + " measure " +
                            (dir / "photo.jpg").string() + " --object-height 10 --json " +
                            (dir / "out.json").string() + extra + " > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream in(dir / "out.json");
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    std::string all;
    if (j.is_object() && j.contains("notes"))
      for (const auto& n : j["notes"]) all += n.get<std::string>() + "\n";
    return all;
  };
  const std::string expected = "focal length from EXIF: 28 mm equivalent, " +
                               std::to_string(int(focal_px_from_35mm(28, {1200, 900}))) + " px";
  EXPECT_NE(notes_of("").find(expected), std::string::npos) << notes_of("");
  EXPECT_EQ(notes_of(" --focal-px 1000").find("EXIF"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace camruler::io
