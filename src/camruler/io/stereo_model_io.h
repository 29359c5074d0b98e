// Distance-and-size models (stereo/distance_model.h) in OpenCV FileStorage YAML, as written by
// `camruler stereo fit`: key `model` (pinhole | linear | mlp) and that model's parameters.
#pragma once

#include "camruler/stereo/distance_model.h"

#include <string>
#include <variant>

namespace camruler::io {

std::string write_distance_model(const std::string& path, const stereo::DistanceModel& model);
std::variant<stereo::DistanceModel, std::string> read_distance_model(const std::string& path);

}  // namespace camruler::io
