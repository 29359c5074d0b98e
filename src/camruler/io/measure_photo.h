// One photo, from its file bytes to a measurement report: the decode every caller shares (the
// half-size JPEG decode of large photos, EXIF orientation, the loader's checks), the focal length
// from EXIF for the height correction, measure_image(), and the report in the photo's own pixels
// with the notes that say how it was decoded. `camruler measure`, `camruler eval measure` and
// POST /api/measure all call it, so one photo gets one answer whichever way it comes in.
//
//   MeasurePhotoOptions options;
//   options.measure.reference = *parse_reference_spec("letter");
//   auto result = measure_photo_file("card.jpg", options);
//   if (auto* m = std::get_if<PhotoMeasurement>(&result)) use(m->report);
//   else report_error(std::get<LoadError>(result).message);
#pragma once

#include "camruler/io/image_loader.h"
#include "camruler/measure/measure_pipeline.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace camruler::io {

// JPEGs over this size are decoded at half size (the decoder's DCT scaling): about 3x faster, and
// the sheet and its objects still span hundreds of pixels.
inline constexpr double kReduceAboveMegapixels = 8.0;

struct MeasurePhotoOptions {
  measure::MeasureOptions measure;  // pixel positions in it (boxes, corners) are in photo pixels
  bool full_resolution = false;     // decode every pixel, even of a photo over 8 megapixels
  double max_megapixels = 200.0;    // decoded size limit (LoadErrorKind::kTooLarge beyond it)
  bool keep_image = false;          // return the decoded photo (to draw on it)
};

struct PhotoMeasurement {
  // In the photo's own pixels (as after EXIF orientation), whatever size it was decoded at.
  measure::MeasureReport report;
  int reduction = 1;       // photo pixels per decoded pixel (1 or 2)
  cv::Size original_size;  // the photo's size after EXIF orientation
  cv::Mat image;           // the decoded photo (only with keep_image), `reduction` times smaller
};

// A LoadError when the bytes are not a usable image (its message is one sentence); otherwise the
// report, which may itself say the measurement failed (report.ok()).
std::variant<PhotoMeasurement, LoadError> measure_photo(const std::vector<uint8_t>& bytes,
                                                        const std::string& name,
                                                        const MeasurePhotoOptions& options);
std::variant<PhotoMeasurement, LoadError> measure_photo_file(const std::string& path,
                                                             const MeasurePhotoOptions& options);

}  // namespace camruler::io
