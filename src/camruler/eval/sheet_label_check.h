// The paper's dataset check (`camruler eval detect`): a label of the sheet class whose box aspect
// ratio (long side over short) deviates from the sheet's by more than a tolerance is flagged, since
// a sheet seen from above is a rectangle of that shape and such a label is likely wrong.
#pragma once

#include <opencv2/core.hpp>

#include <set>
#include <string>
#include <vector>

namespace camruler::eval {

struct FlaggedSheetLabel {
  std::string label_file;
  int line = 0;
  double aspect = 0;     // the box's long side over its short side
  double deviation = 0;  // |aspect / sheet aspect - 1|
};

class SheetLabelCheck {
 public:
  // sheet_aspect: the sheet's long side over its short side (A4: 1.414); tolerance: e.g. 0.15.
  SheetLabelCheck(std::set<int> sheet_class_ids, double sheet_aspect, double tolerance);

  // One label: counted and judged when its class is a sheet and its box has an area.
  void add(const std::string& label_file, int line, int class_id, const cv::Rect2d& box);

  int sheet_labels() const { return sheet_labels_; }
  const std::vector<FlaggedSheetLabel>& flagged() const { return flagged_; }

 private:
  std::set<int> sheet_ids_;
  double sheet_aspect_;
  double tolerance_;
  int sheet_labels_ = 0;
  std::vector<FlaggedSheetLabel> flagged_;
};

}  // namespace camruler::eval
