#include "camruler/stereo/disparity_kind.h"

namespace camruler::stereo {

const char* disparity_kind_name(DisparityKind kind) {
  switch (kind) {
    case DisparityKind::kSubpixel:
      return "subpixel";
    case DisparityKind::kPaper:
      return "paper";
  }
  return "?";
}

std::optional<DisparityKind> parse_disparity_kind(const std::string& name) {
  for (DisparityKind k : {DisparityKind::kSubpixel, DisparityKind::kPaper})
    if (name == disparity_kind_name(k)) return k;
  return std::nullopt;
}

double disparity_of(const StereoMatch& match, DisparityKind kind) {
  return kind == DisparityKind::kPaper ? match.disparity_paper_px : match.disparity_px;
}

}  // namespace camruler::stereo
