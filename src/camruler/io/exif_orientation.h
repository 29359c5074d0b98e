// The EXIF orientation tag (1..8, TIFF/EXIF 2.32 section 4.6.4) and turning stored pixels into the
// upright photo, exactly as cv::imread does (transpose and flips in the same order).
//
//   int orientation = exif_orientation(app1_payload);   // 6: a phone held upright
//   cv::Mat upright = apply_exif_orientation(stored, orientation);
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <span>

namespace camruler::io {

// From an APP1 payload ("Exif\0\0" then the TIFF structure); 1 (as stored) when the tag is
// absent, malformed or out of range.
int exif_orientation(std::span<const uint8_t> app1_payload);

cv::Mat apply_exif_orientation(const cv::Mat& stored, int orientation);

// The size of the upright photo: orientations 5 to 8 swap width and height.
cv::Size oriented_size(cv::Size stored, int orientation);

// Which edge of the upright photo the stored image's last rows end up on: "bottom", "top",
// "left" or "right".
const char* edge_of_last_stored_rows(int orientation);

}  // namespace camruler::io
