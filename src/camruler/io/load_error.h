// Why a photo could not be read: one kind for the caller's exit code or HTTP status, and one
// sentence for the user.
#pragma once

#include <string>

namespace camruler::io {

enum class LoadErrorKind { kNotFound, kEmpty, kNotAnImage, kTruncated, kTooLarge };

struct LoadError {
  LoadErrorKind kind;
  std::string message;  // one sentence: what was wrong and what to do
};

}  // namespace camruler::io
