// The camera's focal length in pixels from a photo's EXIF data: the 35 mm-equivalent focal length
// (tag FocalLengthIn35mmFilm, which phones write) scaled by the image diagonal. A 35 mm frame is
// 36 x 24 mm, diagonal 43.27 mm; "equivalent" matches the diagonal field of view (CIPA DC-008),
// so f_px = f_35 * diagonal_px / 43.27, whatever the sensor's aspect and the photo's rotation.
// Phones round f_35 to whole millimetres, so the value is good to a few percent: enough for the
// height correction, which is what it is used for when --focal-px is not given.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace camruler::io {

struct ExifFocal {
  double focal_35mm = 0;  // the tag's value, mm
  double focal_px = 0;    // for an image of the size given
};

// nullopt when the file or bytes carry no EXIF focal length (PNG, screenshots, stripped photos).
std::optional<ExifFocal> exif_focal_from_bytes(std::span<const uint8_t> bytes, cv::Size image_size);
std::optional<ExifFocal> exif_focal_from_file(const std::string& path, cv::Size image_size);

// The report note that says where the focal length came from: "focal length from EXIF: 26 mm
// equivalent, 3005 px".
std::string exif_focal_note(const ExifFocal& focal);

// f_px from a 35 mm-equivalent focal length and an image size (the formula above).
double focal_px_from_35mm(double focal_35mm, cv::Size image_size);

}  // namespace camruler::io
