#include "camruler/detect/detection_metrics.h"

#include "camruler/detect/nms.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

namespace camruler::detect {
namespace {

constexpr double kEps = 1e-16;

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[std::size_t(i)] = a + (b - a) * i / (n - 1);
  return v;
}

// Ultralytics smooth(y, f=0.1): box filter of odd width round(2 f n) / 2 * 2 + 1, edges repeated.
std::vector<double> smooth(const std::vector<double>& y, double f) {
  const int nf = int(std::lround(y.size() * f * 2)) / 2 + 1;
  const int half = nf / 2;
  std::vector<double> padded(std::size_t(half), y.front());
  padded.insert(padded.end(), y.begin(), y.end());
  padded.insert(padded.end(), std::size_t(half), y.back());
  std::vector<double> out(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    out[k] = std::accumulate(padded.begin() + long(k), padded.begin() + long(k) + nf, 0.0) / nf;
  }
  return out;
}

}  // namespace

double interp(double x, const std::vector<double>& xp, const std::vector<double>& fp, double left) {
  if (xp.empty()) return left;
  if (x < xp.front()) return left;
  if (x >= xp.back()) return fp.back();
  const std::size_t j = std::size_t(std::upper_bound(xp.begin(), xp.end(), x) - xp.begin()) - 1;
  const double t = (x - xp[j]) / (xp[j + 1] - xp[j]);
  return fp[j] + t * (fp[j + 1] - fp[j]);
}

double average_precision(const std::vector<double>& recall, const std::vector<double>& precision) {
  std::vector<double> mrec = {0.0}, mpre = {1.0};
  mrec.insert(mrec.end(), recall.begin(), recall.end());
  mrec.push_back(1.0);
  mpre.insert(mpre.end(), precision.begin(), precision.end());
  mpre.push_back(0.0);
  for (std::size_t i = mpre.size() - 1; i > 0; --i) mpre[i - 1] = std::max(mpre[i - 1], mpre[i]);
  const std::vector<double> x = linspace(0, 1, 101);
  std::vector<double> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = interp(x[i], mrec, mpre, mpre.front());
  double area = 0;  // numpy.trapz
  for (std::size_t i = 1; i < x.size(); ++i) area += (x[i] - x[i - 1]) * (y[i] + y[i - 1]) / 2;
  return area;
}

void DetectionEvaluator::add(const std::vector<Detection>& predictions,
                             const std::vector<LabeledBox>& labels) {
  ++images_;
  for (const LabeledBox& l : labels) label_classes_.push_back(l.class_id);
  // Ultralytics match_predictions: per IoU threshold, candidate (label, prediction) pairs of the
  // same class with IoU >= t, by IoU descending; each prediction keeps its best pair; then, in
  // prediction order, each label keeps its first.
  std::vector<std::vector<double>> iou(labels.size(), std::vector<double>(predictions.size(), 0));
  for (std::size_t l = 0; l < labels.size(); ++l) {
    for (std::size_t p = 0; p < predictions.size(); ++p) {
      if (labels[l].class_id == predictions[p].class_id) {
        iou[l][p] = box_iou(labels[l].box_in_image, predictions[p].box_in_image);
      }
    }
  }
  std::vector<Scored> scored(predictions.size());
  for (std::size_t p = 0; p < predictions.size(); ++p) {
    scored[p] = {predictions[p].score, predictions[p].class_id, {}};
  }
  for (int t = 0; t < 10; ++t) {
    const double threshold = 0.5 + 0.05 * t;
    std::vector<std::pair<std::size_t, std::size_t>> matches;  // (label, prediction)
    for (std::size_t l = 0; l < labels.size(); ++l) {
      for (std::size_t p = 0; p < predictions.size(); ++p) {
        if (iou[l][p] >= threshold && iou[l][p] > 0) matches.push_back({l, p});
      }
    }
    std::stable_sort(matches.begin(), matches.end(), [&](const auto& a, const auto& b) {
      return iou[a.first][a.second] > iou[b.first][b.second];
    });
    std::map<std::size_t, std::size_t> by_prediction;  // prediction -> label, sorted by prediction
    for (const auto& [l, p] : matches) by_prediction.emplace(p, l);
    std::set<std::size_t> labels_used;
    for (const auto& [p, l] : by_prediction) {
      if (labels_used.insert(l).second) scored[p].correct[std::size_t(t)] = true;
    }
  }
  scored_.insert(scored_.end(), scored.begin(), scored.end());
}

DetectionMetrics DetectionEvaluator::compute() const {
  DetectionMetrics m;
  m.images = images_;
  m.labels = int(label_classes_.size());
  std::map<int, int> label_count;
  for (int c : label_classes_) ++label_count[c];
  std::vector<std::size_t> order(scored_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return scored_[a].score > scored_[b].score;
  });
  const std::vector<double> px = linspace(0, 1, 1000);
  std::vector<std::vector<double>> p_curve, r_curve;
  for (const auto& [c, n_labels] : label_count) {
    ClassMetrics cm;
    cm.class_id = c;
    cm.labels = n_labels;
    std::vector<double> neg_conf;
    std::array<std::vector<double>, 10> recall, precision;
    std::array<double, 10> tp{}, fp{};
    for (std::size_t i : order) {
      const Scored& s = scored_[i];
      if (s.class_id != c) continue;
      ++cm.predictions;
      neg_conf.push_back(-double(s.score));
      for (std::size_t t = 0; t < 10; ++t) {
        tp[t] += s.correct[t];
        fp[t] += !s.correct[t];
        recall[t].push_back(tp[t] / (n_labels + kEps));
        precision[t].push_back(tp[t] / (tp[t] + fp[t]));
      }
    }
    std::vector<double> pc(px.size(), 0.0), rc(px.size(), 0.0);
    if (cm.predictions > 0) {
      for (std::size_t k = 0; k < px.size(); ++k) {
        rc[k] = interp(-px[k], neg_conf, recall[0], 0.0);
        pc[k] = interp(-px[k], neg_conf, precision[0], 1.0);
      }
      double sum = 0;
      for (std::size_t t = 0; t < 10; ++t) {
        const double ap = average_precision(recall[t], precision[t]);
        if (t == 0) cm.ap50 = ap;
        sum += ap;
      }
      cm.ap50_95 = sum / 10;
    }
    p_curve.push_back(pc);
    r_curve.push_back(rc);
    m.per_class.push_back(cm);
  }
  if (m.per_class.empty()) return m;
  std::vector<double> mean_f1(px.size(), 0.0);
  for (std::size_t ci = 0; ci < m.per_class.size(); ++ci) {
    for (std::size_t k = 0; k < px.size(); ++k) {
      const double p = p_curve[ci][k], r = r_curve[ci][k];
      mean_f1[k] += 2 * p * r / (p + r + kEps) / double(m.per_class.size());
    }
  }
  const std::vector<double> smoothed = smooth(mean_f1, 0.1);
  const std::size_t best =
      std::size_t(std::max_element(smoothed.begin(), smoothed.end()) - smoothed.begin());
  m.best_confidence = px[best];
  for (std::size_t ci = 0; ci < m.per_class.size(); ++ci) {
    ClassMetrics& cm = m.per_class[ci];
    cm.precision = p_curve[ci][best];
    cm.recall = r_curve[ci][best];
    cm.f1 = 2 * cm.precision * cm.recall / (cm.precision + cm.recall + kEps);
    const double n = double(m.per_class.size());
    m.precision += cm.precision / n;
    m.recall += cm.recall / n;
    m.f1 += cm.f1 / n;
    m.map50 += cm.ap50 / n;
    m.map50_95 += cm.ap50_95 / n;
  }
  return m;
}

}  // namespace camruler::detect
