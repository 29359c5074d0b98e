// CLEAR-MOT and identity metrics of a tracker's output against ground truth, as defined by
// Bernardin & Stiefelhagen 2008 (MOTA, ID switches, fragmentations), Li et al. 2009 (MT / ML) and
// Ristani et al. 2016 (IDF1), matching py-motmetrics' conventions: a prediction matches a ground
// truth box when IoU >= iou_threshold; per frame, correspondences of the previous frame are kept
// while still valid, the rest is a minimum-cost (1 - IoU) assignment.
// HOTA follows Luiten et al. 2021 as implemented by TrackEval (trackeval/metrics/hota.py): for
// each alpha in 0.05, 0.10, ..., 0.95, per-frame matches maximize IoU times the global alignment
// score of the two identities, pairs below alpha are dropped, and HOTA(alpha) =
// sqrt(DetA * AssA); the reported HOTA, DetA, AssA and LocA are the means over the 19 alphas.
//
//   MotReport r = evaluate_mot(ground_truth, predictions);
//   // r.mota, r.idf1, r.id_switches ...
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::track {

struct MotBox {
  int frame = 0;  // 1-based
  int id = 0;     // track or ground-truth identity
  cv::Rect2d box_in_image;
};

struct MotOptions {
  double iou_threshold = 0.5;
  double mostly_tracked_ratio = 0.8;  // MT: tracked in at least this share of its frames
  double mostly_lost_ratio = 0.2;     // ML: tracked in less than this share
};

struct MotReport {
  int frames = 0;
  int ground_truth_boxes = 0, predicted_boxes = 0;
  int ground_truth_ids = 0, predicted_ids = 0;
  int true_positives = 0, false_positives = 0, false_negatives = 0;
  int id_switches = 0;
  int fragmentations = 0;
  int mostly_tracked = 0, partially_tracked = 0, mostly_lost = 0;
  double mota = 0;  // 1 - (FN + FP + IDSW) / GT boxes (can be negative)
  double motp = 0;  // mean IoU of the matches
  double precision = 0, recall = 0;
  int idtp = 0, idfp = 0, idfn = 0;
  double idf1 = 0, idp = 0, idr = 0;
  double hota = 0, deta = 0, assa = 0, loca = 0;
};

MotReport evaluate_mot(const std::vector<MotBox>& ground_truth,
                       const std::vector<MotBox>& predictions, const MotOptions& options = {});

}  // namespace camruler::track
