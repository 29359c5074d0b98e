#include "camruler/io/exif_focal.h"

#include <libexif/exif-data.h>

#include <cmath>
#include <memory>

namespace camruler::io {
namespace {

struct ExifDataFree {
  void operator()(ExifData* d) const { exif_data_unref(d); }
};
using ExifPtr = std::unique_ptr<ExifData, ExifDataFree>;

std::optional<ExifFocal> focal_of(const ExifPtr& data, cv::Size image_size) {
  if (!data || image_size.width <= 0 || image_size.height <= 0) return std::nullopt;
  ExifEntry* entry = exif_data_get_entry(data.get(), EXIF_TAG_FOCAL_LENGTH_IN_35MM_FILM);
  if (!entry || entry->format != EXIF_FORMAT_SHORT || entry->components < 1) return std::nullopt;
  const double f35 = exif_get_short(entry->data, exif_data_get_byte_order(data.get()));
  // 0 means unknown; anything past a 2000 mm equivalent is not a camera a sheet is measured with.
  if (!(f35 > 0 && f35 < 2000)) return std::nullopt;
  return ExifFocal{f35, focal_px_from_35mm(f35, image_size)};
}

}  // namespace

double focal_px_from_35mm(double focal_35mm, cv::Size image_size) {
  const double diagonal_35mm = std::hypot(36.0, 24.0);
  return focal_35mm * std::hypot(double(image_size.width), double(image_size.height)) /
         diagonal_35mm;
}

std::string exif_focal_note(const ExifFocal& focal) {
  return "focal length from EXIF: " + std::to_string(int(focal.focal_35mm)) + " mm equivalent, " +
         std::to_string(int(focal.focal_px)) + " px";
}

std::optional<ExifFocal> exif_focal_from_bytes(std::span<const uint8_t> bytes,
                                               cv::Size image_size) {
  if (bytes.size() < 4 || bytes.size() > 0xFFFFFFFFu) return std::nullopt;
  return focal_of(ExifPtr(exif_data_new_from_data(bytes.data(), unsigned(bytes.size()))),
                  image_size);
}

std::optional<ExifFocal> exif_focal_from_file(const std::string& path, cv::Size image_size) {
  return focal_of(ExifPtr(exif_data_new_from_file(path.c_str())), image_size);
}

}  // namespace camruler::io
