#include "camruler/server/upload_checks.h"

#include "../io/hostile_images.h"

#include <gtest/gtest.h>

namespace camruler::server {
namespace {

TEST(SniffImageType, KnowsTheImageFormatsByTheirFirstBytes) {
  EXPECT_EQ(sniff_image_type("\xFF\xD8\xFF\xE0...."), "image/jpeg");
  EXPECT_EQ(sniff_image_type("\x89PNG\r\n\x1A\n...."), "image/png");
  EXPECT_EQ(sniff_image_type(std::string("RIFF\x10\0\0\0WEBPVP8 ", 16)), "image/webp");
  const io::ImageFormatSet all = io::ImageFormatSet::all();
  EXPECT_EQ(sniff_image_type(std::string("II*\0....", 8), all), "image/tiff");
  EXPECT_EQ(sniff_image_type(std::string("MM\0*....", 8), all), "image/tiff");
  EXPECT_EQ(sniff_image_type("BM" + std::string(30, '\x01'), all), "image/bmp");
}

TEST(SniffImageType, TiffAndBmpOnlyWhenAskedFor) {
  EXPECT_FALSE(sniff_image_type(std::string("II*\0....", 8)));
  EXPECT_FALSE(sniff_image_type("BM" + std::string(30, '\x01')));
}

TEST(RefuseUpload, BombsAre413BeforeDecoding) {
  const io::AdmissionPolicy policy = default_upload_policy();
  const auto bomb = io::testing::webp_of_one_colour(16383, 16383);
  auto refusal =
      refuse_upload({reinterpret_cast<const char*>(bomb.data()), bomb.size()}, "bomb.webp", policy);
  ASSERT_TRUE(refusal);
  EXPECT_EQ(refusal->status, 413);
  EXPECT_EQ(refusal->code, "image_too_large");
  EXPECT_EQ(refusal->message,
            "bomb.webp: the image is 16383x16383, over the limit of 100 megapixels for WebP; "
            "downscale it first.");
}

TEST(RefuseUpload, EachKindOfBadUploadHasItsStatus) {
  const io::AdmissionPolicy policy = default_upload_policy();
  EXPECT_EQ(refuse_upload("", "e", policy)->status, 400);
  EXPECT_EQ(refuse_upload("", "e", policy)->code, "empty_upload");
  EXPECT_EQ(refuse_upload("%PDF-1.7 ...", "doc.pdf", policy)->status, 415);
  const auto tiff = io::testing::tiff_of_one_value(30, 20);
  auto scan =
      refuse_upload({reinterpret_cast<const char*>(tiff.data()), tiff.size()}, "scan.tif", policy);
  ASSERT_TRUE(scan);
  EXPECT_EQ(scan->status, 415);
  EXPECT_EQ(scan->message,
            "scan.tif: TIFF images are not accepted here (JPEG, PNG or WebP expected).");
  io::AdmissionPolicy with_tiff = policy;
  with_tiff.formats = io::ImageFormatSet::all();
  EXPECT_FALSE(refuse_upload({reinterpret_cast<const char*>(tiff.data()), tiff.size()}, "scan.tif",
                             with_tiff));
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
