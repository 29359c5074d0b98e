// The one mapping from a library result's Status (core/status.h) to the HTTP status of the API's
// reply: every service derives its error replies' status here.
#pragma once

#include "camruler/core/status.h"

namespace camruler::server {

// 200 for kOk; 400 for what the client sent wrong (options, empty or truncated uploads, a bad
// field, a model the server does not have); 413 too large; 415 not an image; 422 a well-formed
// request that has no answer (no reference found, ambiguous); 500 for the server's own failures.
int http_status(Status status);

}  // namespace camruler::server
