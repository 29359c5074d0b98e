#include "camruler/plane/locate_pipeline.h"

#include <vector>

namespace camruler::plane {
namespace {

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

std::vector<detect::Detection> detect_serialised(const DetectorSource& source, const cv::Mat& bgr) {
  if (!source.serialise) return source.detector->detect(bgr);
  std::lock_guard lock(*source.serialise);
  return source.detector->detect(bgr);
}

}  // namespace

std::string locate_options_problem(const LocateOptions& options) {
  if (options.k < 0 || options.k > kMaxCandidateCount)
    return "Algorithm 2's candidate count k must be a whole number from 0 (all of E_l) to " +
           std::to_string(kMaxCandidateCount);
  return "";
}

std::string object_source_problem(const ObjectSource& source) {
  return std::visit(
      Overloaded{[](const BoardDifferenceSource&) { return std::string(); },
                 [](const BackgroundSource& s) {
                   return s.empty.empty() ? std::string("the background photo is empty")
                                          : std::string();
                 },
                 [](const DetectorSource& s) {
                   return s.detector ? std::string() : std::string("no detection model is loaded");
                 },
                 [](const SegmentationSource& s) {
                   return s.segmenter ? std::string()
                                      : std::string("no segmentation model is loaded");
                 }},
      source);
}

std::optional<CorrectionAnchor> parse_correction_anchor(std::string_view name) {
  if (name == "top") return CorrectionAnchor::kTopFace;
  if (name == "half") return CorrectionAnchor::kSilhouetteHalf;
  return std::nullopt;
}

const char* correction_anchor_name(CorrectionAnchor anchor) {
  return anchor == CorrectionAnchor::kTopFace ? "top" : "half";
}

LocateReport locate_photo(const PlaneCalibration& calibration, const cv::Mat& bgr,
                          const ObjectSource& source, const LocateOptions& options) {
  if (std::string problem = object_source_problem(source); !problem.empty()) {
    LocateReport report;
    report.reason = std::move(problem);
    return report;
  }
  return std::visit(
      Overloaded{
          [&](const BoardDifferenceSource&) { return locate_objects(calibration, bgr, options); },
          [&](const BackgroundSource& s) {
            return locate_objects_against_background(calibration, bgr, s.empty, options);
          },
          [&](const DetectorSource& s) {
            const std::vector<detect::Detection> detections = detect_serialised(s, bgr);
            return locate_objects(calibration, bgr, options, &detections);
          },
          [&](const SegmentationSource& s) {
            const ModelFacesReport faces =
                pair_faces(s.segmenter->segment(bgr), s.classes, s.pairing);
            return locate_objects(calibration, bgr, options, nullptr, &faces.objects);
          }},
      source);
}

}  // namespace camruler::plane
