#include "camruler/stereo/stereo_pipeline_options.h"

#include "camruler/track/tracker_config.h"

namespace camruler::stereo {

namespace {

PipelineError invalid(std::string message) {
  return {PipelineStatus::kInvalidOptions, std::move(message)};
}

}  // namespace

std::optional<PipelineError> StereoPipelineOptions::validate() const {
  if (const auto* detector = std::get_if<DetectorObjects>(&objects);
      detector && detector->model_path.empty())
    return invalid("the detector needs a model file");
  if (detect_workers < 1 || detect_workers > 16)
    return invalid("the frames detected at once must be 1 to 16");
  if (detect_every < 1) return invalid("detection every N frames needs N of at least 1");
  if (!(match.min_score >= -1 && match.min_score <= 1))
    return invalid("the NCC score gate must lie in [-1, 1]");
  if (tracker != "none" && !track::builtin_tracker_config(tracker))
    return invalid("the tracker is botsort, bytetrack or none");
  if (!model && !calibration)
    return invalid("the pinhole model needs a calibration, or a focal length and baseline");
  if (calibration && (calibration->translation_right_from_left.empty() ||
                      calibration->rotation_right_from_left.empty()))
    return PipelineError{PipelineStatus::kBadInput, "the calibration lacks the extrinsics R and T"};
  return std::nullopt;
}

}  // namespace camruler::stereo
