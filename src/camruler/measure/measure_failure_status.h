// The Status (core/status.h) of a measurement's failure, from which the CLI's exit code and the
// server's HTTP status are derived (apps/camruler/exit_codes.h, server/http_status.h).
#pragma once

#include "camruler/core/status.h"
#include "camruler/measure/measure_pipeline.h"

namespace camruler::measure {

// kOk for kNone; kAmbiguous for several references; kInvalidOptions for a box outside the photo
// or off the reference's plane (the caller's option); kBadInput for options that do not fit this
// photo; kNoReference for no reference, a low confidence or a partly visible one.
Status failure_status(MeasureFailure failure);

}  // namespace camruler::measure
