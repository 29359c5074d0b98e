// Exit codes of the camruler program, documented in docs/CLI.md. Stable: scripts depend on them.
#pragma once

#include "camruler/core/status.h"

namespace camruler::app {

enum ExitCode : int {
  kExitOk = 0,
  kExitPartial = 1,  // a batch ran, but at least one input failed (each failure on stderr)
  kExitUsage = 2,    // bad option or option value
  kExitInput = 3,    // unreadable, empty, truncated, non-image or oversized input file
  kExitNoReference =
      4,  // no reference (sheet, card, disc, board) found, or below the confidence gate
  kExitAmbiguous = 5,  // more than one reference found
  kExitModel = 6,      // model file missing, unreadable or unsupported
  kExitOutput = 7,     // an output file could not be written
  kExitInternal = 70,  // a bug: please report it
};

// The exit code of a library result's status (core/status.h): every command derives its code
// from the status here, so one kind of failure has one code whichever command meets it.
ExitCode exit_code_of(Status status);

}  // namespace camruler::app
