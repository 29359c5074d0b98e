// Text that came from a client, made safe for one line of the server log: control characters
// (ESC, BEL, CR, LF, DEL, ...), bytes outside ASCII and backslashes are written as \xNN or \\, so
// that a crafted path can neither forge log lines nor send escape sequences to the terminal.
//
//   log(escape_for_log(req.path));   // "/\x1b]0;x\x07\x0a" instead of a retitled terminal
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace camruler::server {

// At most `max_bytes` of `text` are kept; a cut is marked with "...".
std::string escape_for_log(std::string_view text, std::size_t max_bytes = 512);

}  // namespace camruler::server
