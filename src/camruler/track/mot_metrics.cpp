#include "camruler/track/mot_metrics.h"

#include "camruler/track/box_cost.h"
#include "camruler/track/linear_assignment.h"

#include <algorithm>
#include <map>
#include <set>

namespace camruler::track {

namespace {

struct GtHistory {
  int frames = 0;            // frames where the object is in the ground truth
  int tracked = 0;           // of which matched
  int last_pred = -1;        // prediction ID it was last matched to (-1: never)
  bool was_tracked = false;  // matched in its previous ground-truth frame
  bool ever_tracked = false;
};

}  // namespace

MotReport evaluate_mot(const std::vector<MotBox>& gt, const std::vector<MotBox>& pred,
                       const MotOptions& options) {
  MotReport r;
  std::map<int, std::vector<const MotBox*>> gt_by_frame, pred_by_frame;
  std::set<int> frames, gt_ids, pred_ids;
  for (const MotBox& b : gt) {
    gt_by_frame[b.frame].push_back(&b);
    frames.insert(b.frame);
    gt_ids.insert(b.id);
  }
  for (const MotBox& b : pred) {
    pred_by_frame[b.frame].push_back(&b);
    frames.insert(b.frame);
    pred_ids.insert(b.id);
  }
  r.frames = int(frames.size());
  r.ground_truth_boxes = int(gt.size());
  r.predicted_boxes = int(pred.size());
  r.ground_truth_ids = int(gt_ids.size());
  r.predicted_ids = int(pred_ids.size());

  std::map<int, GtHistory> history;
  std::map<int, int> previous_match;  // gt id -> pred id matched in the previous frame
  std::map<std::pair<int, int>, int> overlap_frames;  // (gt id, pred id) -> frames with IoU >= t
  double iou_sum = 0;
  const double t = options.iou_threshold;
  static const std::vector<const MotBox*> kNone;
  for (int f : frames) {
    const auto git = gt_by_frame.find(f);
    const auto pit = pred_by_frame.find(f);
    const std::vector<const MotBox*>& g = git == gt_by_frame.end() ? kNone : git->second;
    const std::vector<const MotBox*>& p = pit == pred_by_frame.end() ? kNone : pit->second;
    CostMatrix iou(int(g.size()), int(p.size()), 0.0);
    for (size_t i = 0; i < g.size(); ++i)
      for (size_t j = 0; j < p.size(); ++j) {
        const double v = box_iou(g[i]->box_in_image, p[j]->box_in_image);
        iou(int(i), int(j)) = v;
        if (v >= t) ++overlap_frames[{g[i]->id, p[j]->id}];
      }
    std::vector<int> match_of_gt(g.size(), -1);
    std::vector<char> pred_used(p.size(), 0);
    // Keep last frame's correspondences that are still valid.
    for (size_t i = 0; i < g.size(); ++i) {
      const auto prev = previous_match.find(g[i]->id);
      if (prev == previous_match.end()) continue;
      for (size_t j = 0; j < p.size(); ++j) {
        if (!pred_used[j] && p[j]->id == prev->second && iou(int(i), int(j)) >= t) {
          match_of_gt[i] = int(j);
          pred_used[j] = 1;
          break;
        }
      }
    }
    // Assign the rest by minimum 1 - IoU among valid pairs.
    std::vector<int> free_g, free_p;
    for (size_t i = 0; i < g.size(); ++i)
      if (match_of_gt[i] < 0) free_g.push_back(int(i));
    for (size_t j = 0; j < p.size(); ++j)
      if (!pred_used[j]) free_p.push_back(int(j));
    CostMatrix cost(int(free_g.size()), int(free_p.size()), 2.0);
    for (size_t a = 0; a < free_g.size(); ++a)
      for (size_t b = 0; b < free_p.size(); ++b) {
        const double v = iou(free_g[a], free_p[b]);
        if (v >= t) cost(int(a), int(b)) = 1.0 - v;
      }
    for (auto [a, b] : linear_assignment(cost, 1.0 - t + 1e-12).matches) {
      match_of_gt[free_g[a]] = free_p[b];
      pred_used[free_p[b]] = 1;
    }
    std::map<int, int> current_match;
    for (size_t i = 0; i < g.size(); ++i) {
      GtHistory& h = history[g[i]->id];
      ++h.frames;
      const int j = match_of_gt[i];
      if (j < 0) {
        ++r.false_negatives;
        h.was_tracked = false;
        continue;
      }
      ++r.true_positives;
      ++h.tracked;
      iou_sum += iou(int(i), j);
      const int pid = p[j]->id;
      if (h.last_pred >= 0 && h.last_pred != pid) ++r.id_switches;
      if (h.ever_tracked && !h.was_tracked) ++r.fragmentations;
      h.last_pred = pid;
      h.was_tracked = true;
      h.ever_tracked = true;
      current_match[g[i]->id] = pid;
    }
    for (size_t j = 0; j < p.size(); ++j)
      if (!pred_used[j]) ++r.false_positives;
    previous_match = std::move(current_match);
  }
  for (const auto& [id, h] : history) {
    const double ratio = h.frames > 0 ? double(h.tracked) / h.frames : 0;
    if (ratio >= options.mostly_tracked_ratio) {
      ++r.mostly_tracked;
    } else if (ratio < options.mostly_lost_ratio) {
      ++r.mostly_lost;
    } else {
      ++r.partially_tracked;
    }
  }
  if (r.ground_truth_boxes > 0) {
    r.mota =
        1.0 - double(r.false_negatives + r.false_positives + r.id_switches) / r.ground_truth_boxes;
    r.recall = double(r.true_positives) / r.ground_truth_boxes;
  }
  if (r.true_positives > 0) r.motp = iou_sum / r.true_positives;
  if (r.predicted_boxes > 0) r.precision = double(r.true_positives) / r.predicted_boxes;

  // IDF1: the one-to-one identity mapping that maximizes the frames where mapped boxes overlap.
  std::vector<int> gl(gt_ids.begin(), gt_ids.end()), pl(pred_ids.begin(), pred_ids.end());
  std::map<int, int> gi, pi;
  for (size_t i = 0; i < gl.size(); ++i) gi[gl[i]] = int(i);
  for (size_t j = 0; j < pl.size(); ++j) pi[pl[j]] = int(j);
  CostMatrix id_cost(int(gl.size()), int(pl.size()), 0.0);
  for (const auto& [key, n] : overlap_frames) id_cost(gi[key.first], pi[key.second]) = -n;
  const std::vector<int> mapping = solve_assignment(id_cost);
  for (size_t i = 0; i < mapping.size(); ++i)
    if (mapping[i] >= 0) r.idtp += int(-id_cost(int(i), mapping[i]));
  r.idfn = r.ground_truth_boxes - r.idtp;
  r.idfp = r.predicted_boxes - r.idtp;
  if (r.ground_truth_boxes + r.predicted_boxes > 0)
    r.idf1 = 2.0 * r.idtp / (r.ground_truth_boxes + r.predicted_boxes);
  if (r.predicted_boxes > 0) r.idp = double(r.idtp) / r.predicted_boxes;
  if (r.ground_truth_boxes > 0) r.idr = double(r.idtp) / r.ground_truth_boxes;
  return r;
}

}  // namespace camruler::track
