#include "camruler/core/status.h"

#include "camruler/core/enum_names.h"

namespace camruler {

namespace {

constexpr Status kAllStatuses[] = {
    Status::kOk,          Status::kInvalidOptions, Status::kNotFound,         Status::kEmpty,
    Status::kNotAnImage,  Status::kTruncated,      Status::kTooLarge,         Status::kBadInput,
    Status::kNoReference, Status::kAmbiguous,      Status::kModelUnavailable, Status::kOutputFailed,
    Status::kInternal,
};

}  // namespace

const char* status_name(Status status) {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kInvalidOptions:
      return "invalid_options";
    case Status::kNotFound:
      return "not_found";
    case Status::kEmpty:
      return "empty";
    case Status::kNotAnImage:
      return "not_an_image";
    case Status::kTruncated:
      return "truncated";
    case Status::kTooLarge:
      return "too_large";
    case Status::kBadInput:
      return "bad_input";
    case Status::kNoReference:
      return "no_reference";
    case Status::kAmbiguous:
      return "ambiguous";
    case Status::kModelUnavailable:
      return "model_unavailable";
    case Status::kOutputFailed:
      return "output_failed";
    case Status::kInternal:
      return "internal";
  }
  return "internal";
}

std::optional<Status> parse_status(std::string_view name) {
  return parse_by_name(name, kAllStatuses, status_name);
}

}  // namespace camruler
