#include "camruler/track/mot_metrics.h"

#include "camruler/track/box_cost.h"
#include "camruler/track/linear_assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

using FrameBoxes = std::map<int, std::vector<const MotBox*>>;

// TrackEval's HOTA, step by step (trackeval/metrics/hota.py, eval_sequence).
void compute_hota(const FrameBoxes& gt_by_frame, const FrameBoxes& pred_by_frame,
                  const std::set<int>& frames, const std::map<int, int>& gi,
                  const std::map<int, int>& pi, MotReport& r) {
  constexpr int kAlphas = 19;
  const int G = int(gi.size()), P = int(pi.size());
  if (G == 0 || P == 0) {
    r.hota = r.deta = r.assa = 0;
    r.loca = 1;
    return;
  }
  const double eps = std::numeric_limits<double>::epsilon();
  static const std::vector<const MotBox*> kNone;
  auto boxes = [](const FrameBoxes& m, int f) -> const std::vector<const MotBox*>& {
    const auto it = m.find(f);
    return it == m.end() ? kNone : it->second;
  };
  auto similarity = [](const std::vector<const MotBox*>& g, const std::vector<const MotBox*>& p) {
    CostMatrix s(int(g.size()), int(p.size()), 0.0);
    for (size_t i = 0; i < g.size(); ++i)
      for (size_t j = 0; j < p.size(); ++j)
        s(int(i), int(j)) = box_iou(g[i]->box_in_image, p[j]->box_in_image);
    return s;
  };
  // Global alignment: how much each pair of identities overlaps over the whole sequence.
  std::vector<double> potential(size_t(G) * P, 0.0), gt_count(G, 0.0), pred_count(P, 0.0);
  for (int f : frames) {
    const auto& g = boxes(gt_by_frame, f);
    const auto& p = boxes(pred_by_frame, f);
    for (const MotBox* b : g) ++gt_count[gi.at(b->id)];
    for (const MotBox* b : p) ++pred_count[pi.at(b->id)];
    if (g.empty() || p.empty()) continue;
    const CostMatrix s = similarity(g, p);
    std::vector<double> row_sum(g.size(), 0.0), col_sum(p.size(), 0.0);
    for (size_t i = 0; i < g.size(); ++i)
      for (size_t j = 0; j < p.size(); ++j) {
        row_sum[i] += s(int(i), int(j));
        col_sum[j] += s(int(i), int(j));
      }
    for (size_t i = 0; i < g.size(); ++i)
      for (size_t j = 0; j < p.size(); ++j) {
        const double denom = row_sum[i] + col_sum[j] - s(int(i), int(j));
        if (denom > eps)
          potential[size_t(gi.at(g[i]->id)) * P + pi.at(p[j]->id)] += s(int(i), int(j)) / denom;
      }
  }
  std::vector<double> alignment(size_t(G) * P, 0.0);
  for (int a = 0; a < G; ++a)
    for (int b = 0; b < P; ++b) {
      const double m = potential[size_t(a) * P + b];
      alignment[size_t(a) * P + b] = m / (gt_count[a] + pred_count[b] - m);
    }
  std::vector<std::vector<double>> matches(kAlphas, std::vector<double>(size_t(G) * P, 0.0));
  std::vector<double> tp(kAlphas, 0), fn(kAlphas, 0), fp(kAlphas, 0), loc(kAlphas, 0);
  for (int f : frames) {
    const auto& g = boxes(gt_by_frame, f);
    const auto& p = boxes(pred_by_frame, f);
    if (g.empty() || p.empty()) {
      for (int k = 0; k < kAlphas; ++k) {
        fn[k] += double(g.size());
        fp[k] += double(p.size());
      }
      continue;
    }
    const CostMatrix s = similarity(g, p);
    CostMatrix neg_score(s.rows, s.cols, 0.0);
    for (int i = 0; i < s.rows; ++i)
      for (int j = 0; j < s.cols; ++j)
        neg_score(i, j) = -alignment[size_t(gi.at(g[i]->id)) * P + pi.at(p[j]->id)] * s(i, j);
    const std::vector<int> col_of_row = solve_assignment(neg_score);
    for (int k = 0; k < kAlphas; ++k) {
      const double alpha = 0.05 * (k + 1);
      int n = 0;
      for (int i = 0; i < s.rows; ++i) {
        const int j = col_of_row[i];
        if (j < 0 || s(i, j) < alpha - eps) continue;
        ++n;
        loc[k] += s(i, j);
        matches[k][size_t(gi.at(g[i]->id)) * P + pi.at(p[j]->id)] += 1;
      }
      tp[k] += n;
      fn[k] += double(g.size()) - n;
      fp[k] += double(p.size()) - n;
    }
  }
  double hota = 0, deta = 0, assa = 0, loca = 0;
  for (int k = 0; k < kAlphas; ++k) {
    double ass = 0;
    for (int a = 0; a < G; ++a)
      for (int b = 0; b < P; ++b) {
        const double m = matches[k][size_t(a) * P + b];
        if (m > 0) ass += m * m / std::max(1.0, gt_count[a] + pred_count[b] - m);
      }
    const double ass_a = ass / std::max(1.0, tp[k]);
    const double det_a = tp[k] / std::max(1.0, tp[k] + fn[k] + fp[k]);
    hota += std::sqrt(det_a * ass_a);
    deta += det_a;
    assa += ass_a;
    loca += std::max(1e-10, loc[k]) / std::max(1e-10, tp[k]);
  }
  r.hota = hota / kAlphas;
  r.deta = deta / kAlphas;
  r.assa = assa / kAlphas;
  r.loca = loca / kAlphas;
}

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
  compute_hota(gt_by_frame, pred_by_frame, frames, gi, pi, r);
  return r;
}

}  // namespace camruler::track
