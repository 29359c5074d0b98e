// The one mapping from a library result's Status to the program's exit code.
#include "exit_codes.h"

namespace camruler::app {

ExitCode exit_code_of(Status status) {
  switch (status) {
    case Status::kOk:
      return kExitOk;
    case Status::kInvalidOptions:
      return kExitUsage;
    case Status::kNotFound:
    case Status::kEmpty:
    case Status::kNotAnImage:
    case Status::kTruncated:
    case Status::kTooLarge:
    case Status::kBadInput:
      return kExitInput;
    case Status::kNoReference:
      return kExitNoReference;
    case Status::kAmbiguous:
      return kExitAmbiguous;
    case Status::kModelUnavailable:
      return kExitModel;
    case Status::kOutputFailed:
      return kExitOutput;
    case Status::kInternal:
      return kExitInternal;
  }
  return kExitInternal;
}

}  // namespace camruler::app
