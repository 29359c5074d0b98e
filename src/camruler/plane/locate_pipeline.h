// One photo of a calibrated work plane to a LocateReport, whichever finds the objects: the
// board difference (objects on the squares), the empty cell's photo (anywhere on the plane), a
// detector's boxes or a two-class segmentation model's faces. `camruler locate`, `camruler eval
// locate` and POST /api/locate all call it, so one photo gets one answer whichever way it comes in.
//
//   plane::LocateOptions options;
//   if (const std::string problem = plane::locate_options_problem(options); !problem.empty())
//     fail(problem);                                            // once, before any photo
//   plane::ObjectSource source = plane::BackgroundSource{empty_bgr};
//   plane::LocateReport report = plane::locate_photo(calibration, bgr, source, options);
#pragma once

#include "camruler/detect/detector.h"
#include "camruler/detect/yolo_segmenter.h"
#include "camruler/plane/board_calibration.h"
#include "camruler/plane/locate.h"
#include "camruler/plane/model_faces.h"

#include <opencv2/core.hpp>

#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace camruler::plane {

// Objects are what differs from the board's expected squares (only on the board).
struct BoardDifferenceSource {};

// Objects are what differs from `empty`, the same cell photographed without them by the same
// fixed camera (background_difference.h): on the board or off it.
struct BackgroundSource {
  cv::Mat empty;
};

// Objects are a detector's boxes; each mask is then found inside its box. The detector is not
// owned and must outlive the call; with `serialise`, calls into it hold that mutex (a server
// shares one model between requests).
struct DetectorSource {
  detect::Detector* detector = nullptr;
  std::mutex* serialise = nullptr;
};

// Objects and their top faces and sides are a two-class segmentation model's masks
// (model_faces.h); they replace the model-free face split. Not owned.
struct SegmentationSource {
  detect::YoloSegmenter* segmenter = nullptr;
  FaceClasses classes;
  ModelFacesOptions pairing;
};

using ObjectSource =
    std::variant<BoardDifferenceSource, BackgroundSource, DetectorSource, SegmentationSource>;

// The largest Algorithm 2 candidate count a caller may ask for (0 means all of E_l).
inline constexpr int kMaxCandidateCount = 10000;

// "" when the options can be used; else one sentence naming the option that cannot.
std::string locate_options_problem(const LocateOptions& options);

// "" when the source can be used (a model where one is named, an empty photo where one is
// expected); else one sentence.
std::string object_source_problem(const ObjectSource& source);

// CorrectionAnchor's names on the command line and in the web API: "top" and "half".
std::optional<CorrectionAnchor> parse_correction_anchor(std::string_view name);
const char* correction_anchor_name(CorrectionAnchor anchor);

// The report for `bgr` (a photo by the calibrated camera) with the objects found by `source`.
// A source with a problem (object_source_problem) gives a report with that reason.
LocateReport locate_photo(const PlaneCalibration& calibration, const cv::Mat& bgr,
                          const ObjectSource& source, const LocateOptions& options);

}  // namespace camruler::plane
