#include "camruler/detect/reference_classes.h"

#include <algorithm>
#include <cctype>

namespace camruler::detect {

const std::vector<std::string>& default_reference_class_names() {
  static const std::vector<std::string> names = {"A4_Sheet", "a4", "a4_sheet", "sheet", "paper"};
  return names;
}

bool is_reference_class(const std::string& class_name,
                        const std::vector<std::string>& reference_names) {
  auto lower = [](std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
  };
  const std::string name = lower(class_name);
  return std::any_of(reference_names.begin(), reference_names.end(),
                     [&](const std::string& r) { return lower(r) == name; });
}

SplitDetections split_reference_detections(const std::vector<Detection>& detections,
                                           const std::vector<std::string>& reference_names) {
  SplitDetections out;
  for (const Detection& d : detections) {
    (is_reference_class(d.class_name, reference_names) ? out.references : out.objects).push_back(d);
  }
  return out;
}

}  // namespace camruler::detect
