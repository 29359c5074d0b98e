// Detection accuracy computed the way Ultralytics computes it (ultralytics/utils/metrics.py:
// match_predictions, ap_per_class, compute_ap with 101-point interpolation), so that the figures
// compare with `yolo val`: per class precision, recall and F1 at the confidence that maximizes the
// mean F1 over classes, AP at IoU 0.5 and AP averaged over IoU 0.50:0.05:0.95.
//
//   DetectionEvaluator eval;
//   for (each image) eval.add(detector.detect(image), labels_in_image_pixels);
//   DetectionMetrics m = eval.compute();  // m.map50, m.map50_95, m.per_class[...]
//
// Note what Ultralytics does and this copies: a perfect detector scores AP 0.995, not 1 (the
// precision envelope is 0 at recall 1 in the interpolation). Evaluate with a low confidence
// threshold (Ultralytics' val uses 0.001) so that the precision-recall curve is complete.
#pragma once

#include "camruler/detect/detector.h"

#include <opencv2/core.hpp>

#include <array>
#include <vector>

namespace camruler::detect {

struct LabeledBox {
  cv::Rect2d box_in_image;  // ground truth, original image pixels
  int class_id = 0;
};

struct ClassMetrics {
  int class_id = 0;
  int labels = 0;                            // ground-truth boxes of this class
  int predictions = 0;                       // detections of this class (at any confidence)
  double precision = 0, recall = 0, f1 = 0;  // at the confidence maximizing mean F1
  double ap50 = 0;                           // AP at IoU 0.5
  double ap50_95 = 0;                        // AP averaged over IoU 0.50, 0.55, ..., 0.95
};

struct DetectionMetrics {
  int images = 0;
  int labels = 0;
  std::vector<ClassMetrics> per_class;  // classes that have labels, by class id
  double precision = 0, recall = 0, f1 = 0, map50 = 0, map50_95 = 0;  // means over per_class
  double best_confidence = 0;  // the confidence where precision/recall/F1 are taken
};

class DetectionEvaluator {
 public:
  // One image's detections (any order) and its ground truth, in the same pixel frame.
  void add(const std::vector<Detection>& predictions, const std::vector<LabeledBox>& labels);
  DetectionMetrics compute() const;

 private:
  struct Scored {
    float score;
    int class_id;
    std::array<bool, 10> correct;  // matched at IoU 0.50, 0.55, ..., 0.95
  };
  std::vector<Scored> scored_;
  std::vector<int> label_classes_;
  int images_ = 0;
};

// numpy.interp(x, xp, fp) for increasing xp: fp[0] left of xp, fp.back() at and right of xp.back().
double interp(double x, const std::vector<double>& xp, const std::vector<double>& fp, double left);

// Ultralytics compute_ap: area under the monotone precision envelope, 101-point interpolation.
double average_precision(const std::vector<double>& recall, const std::vector<double>& precision);

}  // namespace camruler::detect
