// The one error shape of camruler's library results: a Status (what kind of failure, which the
// edges turn into an exit code or an HTTP status, each in one place) and a one-sentence message
// for a person.
//
//   Result<PlaneCalibration> read = io::read_plane_calibration(path);
//   if (!read) return fail(read.error());       // read.error().status, read.error().message
//   const PlaneCalibration& calibration = *read;
//
// Result<T> is a std::variant<T, Error> underneath, so std::get_if / std::holds_alternative /
// std::visit work on it as on the variants it replaces.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace camruler {

enum class Status {
  kOk,
  kInvalidOptions,    // options out of range or contradicting each other (a usage error)
  kNotFound,          // a named file does not exist or cannot be opened
  kEmpty,             // an input file with no bytes
  kNotAnImage,        // bytes that no decoder takes (or a format camruler does not read)
  kTruncated,         // an image cut short; the rows it holds may have been decoded
  kTooLarge,          // over a size limit (pixels, bytes)
  kBadInput,          // a readable file whose content is wrong (a calibration, a truth file)
  kNoReference,       // no reference (sheet, card, disc, board) found or below the gate
  kAmbiguous,         // more than one reference fits
  kModelUnavailable,  // a model file missing, unreadable or unsupported
  kOutputFailed,      // an output could not be written
  kInternal,          // a bug
};

const char* status_name(Status status);  // "ok", "invalid_options", "not_found", ...
std::optional<Status> parse_status(std::string_view name);

struct Error {
  Status status = Status::kInternal;
  std::string message;  // one sentence, for a person
};

template <class T>
class Result : public std::variant<T, Error> {
 public:
  using std::variant<T, Error>::variant;

  bool has_value() const { return this->index() == 0; }
  explicit operator bool() const { return has_value(); }
  T& operator*() { return std::get<0>(*this); }
  const T& operator*() const { return std::get<0>(*this); }
  T* operator->() { return &std::get<0>(*this); }
  const T* operator->() const { return &std::get<0>(*this); }
  T& value() { return std::get<0>(*this); }
  const T& value() const { return std::get<0>(*this); }
  const Error& error() const { return std::get<1>(*this); }
  Status status() const { return has_value() ? Status::kOk : error().status; }
};

}  // namespace camruler
