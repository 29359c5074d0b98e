#include "camruler/eval/sheet_label_check.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace camruler::eval {

SheetLabelCheck::SheetLabelCheck(std::set<int> sheet_class_ids, double sheet_aspect,
                                 double tolerance)
    : sheet_ids_(std::move(sheet_class_ids)), sheet_aspect_(sheet_aspect), tolerance_(tolerance) {}

void SheetLabelCheck::add(const std::string& label_file, int line, int class_id,
                          const cv::Rect2d& box) {
  if (!sheet_ids_.count(class_id) || box.width <= 0 || box.height <= 0) return;
  ++sheet_labels_;
  const double ratio = std::max(box.width, box.height) / std::min(box.width, box.height);
  const double deviation = std::abs(ratio / sheet_aspect_ - 1);
  if (deviation > tolerance_) flagged_.push_back({label_file, line, ratio, deviation});
}

}  // namespace camruler::eval
