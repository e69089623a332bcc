// Whether a listening address (HOST:PORT, as --listen, --worker-listen and --http take it)
// is reachable from this machine only. A server without a token file binds nothing else:
// anyone who can reach an open server's port can submit, cancel and lease.
#pragma once

#include <string>

namespace kerf::server {

// True for 127.0.0.0/8, ::1 and "localhost"; false for an empty host (every address),
// 0.0.0.0, ::, any other address or name.
bool is_loopback_listen_address(const std::string& host_port);

}  // namespace kerf::server
