// Why a photo could not be read: the library's one error shape (core/status.h), whose status is
// one of kNotFound, kEmpty, kNotAnImage, kTruncated, kTooLarge (the caller's exit code or HTTP
// status derive from it), and one sentence for the user: what was wrong and what to do.
#pragma once

#include "camruler/core/status.h"

namespace camruler::io {

using LoadErrorKind = Status;
using LoadError = Error;

}  // namespace camruler::io
