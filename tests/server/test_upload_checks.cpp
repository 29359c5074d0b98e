#include "camruler/server/upload_checks.h"

#include <gtest/gtest.h>

namespace camruler::server {
namespace {

TEST(SniffImageType, KnowsTheImageFormatsByTheirFirstBytes) {
  EXPECT_EQ(sniff_image_type("\xFF\xD8\xFF\xE0...."), "image/jpeg");
  EXPECT_EQ(sniff_image_type("\x89PNG\r\n\x1A\n...."), "image/png");
  EXPECT_EQ(sniff_image_type(std::string("II*\0....", 8)), "image/tiff");
  EXPECT_EQ(sniff_image_type(std::string("MM\0*....", 8)), "image/tiff");
  EXPECT_EQ(sniff_image_type("BM" + std::string(30, '\x01')), "image/bmp");
  EXPECT_EQ(sniff_image_type(std::string("RIFF\x10\0\0\0WEBPVP8 ", 16)), "image/webp");
}

TEST(SniffImageType, RefusesEverythingElse) {
  EXPECT_FALSE(sniff_image_type(""));
  EXPECT_FALSE(sniff_image_type("\xFF\xD8"));  // too short to be a JPEG
  EXPECT_FALSE(sniff_image_type("%PDF-1.7"));
  EXPECT_FALSE(sniff_image_type("GIF89a"));
  EXPECT_FALSE(sniff_image_type("<svg xmlns=\"http://www.w3.org/2000/svg\"/>"));
  EXPECT_FALSE(sniff_image_type(std::string("RIFF\x10\0\0\0WAVEfmt ", 16)));
  EXPECT_FALSE(sniff_image_type("BM"));
}

TEST(DisplayName, KeepsOnlyAHarmlessLastComponent) {
  EXPECT_EQ(display_name("photo.jpg"), "photo.jpg");
  EXPECT_EQ(display_name("../../etc/passwd"), "passwd");
  EXPECT_EQ(display_name("C:\\Users\\me\\IMG_0001.JPG"), "IMG_0001.JPG");
  EXPECT_EQ(display_name("a/b/.."), "upload");
  EXPECT_EQ(display_name("..."), "upload");
  EXPECT_EQ(display_name(""), "upload");
  EXPECT_EQ(display_name("dir/"), "upload");
  EXPECT_EQ(display_name("<script>x</script>.png"), "script_.png");
  EXPECT_EQ(display_name("<b onclick=x>.png"), "_b onclick_x_.png");
  EXPECT_EQ(display_name("caf\xC3\xA9 photo.jpg"), "caf__ photo.jpg");
  EXPECT_EQ(display_name(std::string("a\0b.jpg", 7)), "a_b.jpg");
  EXPECT_EQ(display_name(std::string(300, 'x')).size(), 100u);
}

}  // namespace
}  // namespace camruler::server
