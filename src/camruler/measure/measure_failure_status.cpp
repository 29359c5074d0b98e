#include "camruler/measure/measure_failure_status.h"

namespace camruler::measure {

Status failure_status(MeasureFailure failure) {
  switch (failure) {
    case MeasureFailure::kNone:
      return Status::kOk;
    case MeasureFailure::kMultipleReferences:
    case MeasureFailure::kAmbiguousReference:
      return Status::kAmbiguous;
    case MeasureFailure::kInvalidBox:
      return Status::kInvalidOptions;
    case MeasureFailure::kInvalidOptions:
      return Status::kBadInput;
    case MeasureFailure::kNoReference:
    case MeasureFailure::kLowConfidence:
    case MeasureFailure::kPartialReference:
      return Status::kNoReference;
  }
  return Status::kNoReference;
}

}  // namespace camruler::measure
