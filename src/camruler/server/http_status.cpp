#include "camruler/server/http_status.h"

namespace camruler::server {

int http_status(Status status) {
  switch (status) {
    case Status::kOk:
      return 200;
    case Status::kInvalidOptions:
    case Status::kNotFound:
    case Status::kEmpty:
    case Status::kTruncated:
    case Status::kBadInput:
    case Status::kModelUnavailable:
      return 400;
    case Status::kTooLarge:
      return 413;
    case Status::kNotAnImage:
      return 415;
    case Status::kNoReference:
    case Status::kAmbiguous:
      return 422;
    case Status::kOutputFailed:
    case Status::kInternal:
      return 500;
  }
  return 500;
}

}  // namespace camruler::server
