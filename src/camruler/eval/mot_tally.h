// MOT metrics over several sequences (`camruler eval track --synthetic`): the counts summed and the
// ratios recomputed from the sums, as the MOT challenge reports a benchmark; HOTA and its parts,
// which have no counts to sum, are the mean over sequences.
//
//   MotTally tally;
//   for (const auto& run : runs) tally.add(run.report);
//   track::MotReport all = tally.total();
#pragma once

#include "camruler/track/mot_metrics.h"

namespace camruler::eval {

class MotTally {
 public:
  void add(const track::MotReport& sequence);
  int sequences() const { return sequences_; }
  // All zero when nothing was added.
  track::MotReport total() const;

 private:
  track::MotReport sum_;  // counts summed; motp weighted by true positives; HOTA parts summed
  int sequences_ = 0;
};

}  // namespace camruler::eval
