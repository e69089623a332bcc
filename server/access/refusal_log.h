// Refused attempts on stderr (the service manager's journal): who tried what from where and
// why it was refused, never the token. Bounded, so that a client retrying in a loop cannot
// fill the disk: at most kLinesPerMinute a minute, then one line counting the rest.
#pragma once

#include <string_view>

namespace kerf::server {

inline constexpr int kLinesPerMinute = 30;

// `what` is the request ("Submit", "GET /api/jobs"), `peer` its address as the transport names
// it, `why` the refusal's message.
void log_refusal(std::string_view what, std::string_view peer, std::string_view why);

}  // namespace kerf::server
