#include "camruler/eval/mot_tally.h"

#include <algorithm>

namespace camruler::eval {

void MotTally::add(const track::MotReport& r) {
  track::MotReport& t = sum_;
  t.frames += r.frames;
  t.ground_truth_boxes += r.ground_truth_boxes;
  t.predicted_boxes += r.predicted_boxes;
  t.ground_truth_ids += r.ground_truth_ids;
  t.predicted_ids += r.predicted_ids;
  t.true_positives += r.true_positives;
  t.false_positives += r.false_positives;
  t.false_negatives += r.false_negatives;
  t.id_switches += r.id_switches;
  t.fragmentations += r.fragmentations;
  t.mostly_tracked += r.mostly_tracked;
  t.partially_tracked += r.partially_tracked;
  t.mostly_lost += r.mostly_lost;
  t.idtp += r.idtp;
  t.idfp += r.idfp;
  t.idfn += r.idfn;
  t.motp += r.motp * r.true_positives;
  t.hota += r.hota;
  t.deta += r.deta;
  t.assa += r.assa;
  t.loca += r.loca;
  ++sequences_;
}

track::MotReport MotTally::total() const {
  track::MotReport t = sum_;
  if (sequences_ == 0) return t;
  t.hota /= sequences_;
  t.deta /= sequences_;
  t.assa /= sequences_;
  t.loca /= sequences_;
  const double gt = std::max(1, t.ground_truth_boxes), pr = std::max(1, t.predicted_boxes);
  t.mota = 1.0 - (t.false_negatives + t.false_positives + t.id_switches) / gt;
  t.motp = t.true_positives > 0 ? t.motp / t.true_positives : 0;
  t.precision = t.true_positives / pr;
  t.recall = t.true_positives / gt;
  t.idf1 = 2.0 * t.idtp / (gt + pr);
  t.idp = t.idtp / pr;
  t.idr = t.idtp / gt;
  return t;
}

}  // namespace camruler::eval
