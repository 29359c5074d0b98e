#include "camruler/io/exif_orientation.h"

#include <libexif/exif-data.h>

#include <memory>

namespace camruler::io {
namespace {

struct ExifDataFree {
  void operator()(ExifData* d) const { exif_data_unref(d); }
};

}  // namespace

int exif_orientation(std::span<const uint8_t> app1_payload) {
  if (app1_payload.size() < 14 || app1_payload.size() > 0xFFFFu) return 1;
  std::unique_ptr<ExifData, ExifDataFree> data(
      exif_data_new_from_data(app1_payload.data(), unsigned(app1_payload.size())));
  if (!data) return 1;
  // IFD0 describes the main image (IFD1 is the thumbnail): where cv::imread reads it too.
  ExifEntry* entry = exif_content_get_entry(data->ifd[EXIF_IFD_0], EXIF_TAG_ORIENTATION);
  if (!entry || entry->format != EXIF_FORMAT_SHORT || entry->components < 1 || entry->size < 2)
    return 1;
  const int value = exif_get_short(entry->data, exif_data_get_byte_order(data.get()));
  return value >= 1 && value <= 8 ? value : 1;
}

cv::Mat apply_exif_orientation(const cv::Mat& stored, int orientation) {
  cv::Mat out;
  switch (orientation) {
    case 2:
      cv::flip(stored, out, 1);
      return out;
    case 3:
      cv::flip(stored, out, -1);
      return out;
    case 4:
      cv::flip(stored, out, 0);
      return out;
    case 5:
      cv::transpose(stored, out);
      return out;
    case 6:
      cv::transpose(stored, out);
      cv::flip(out, out, 1);
      return out;
    case 7:
      cv::transpose(stored, out);
      cv::flip(out, out, -1);
      return out;
    case 8:
      cv::transpose(stored, out);
      cv::flip(out, out, 0);
      return out;
    default:
      return stored;
  }
}

cv::Size oriented_size(cv::Size stored, int orientation) {
  return orientation >= 5 && orientation <= 8 ? cv::Size(stored.height, stored.width) : stored;
}

const char* edge_of_last_stored_rows(int orientation) {
  switch (orientation) {
    case 3:
    case 4:
      return "top";
    case 5:
    case 8:
      return "right";
    case 6:
    case 7:
      return "left";
    default:
      return "bottom";
  }
}

}  // namespace camruler::io
