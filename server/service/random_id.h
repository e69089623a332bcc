// Random ids for jobs and leases: random rather than counted, so that ids from servers sharing
// a database (or a server restarted) never collide.
#pragma once

#include <string>

namespace kerf::server {

// `prefix`, then `hex_digits` (1 to 16) random hexadecimal digits: "job-" and 12 give job ids.
std::string random_id(const std::string& prefix, int hex_digits);

}  // namespace kerf::server
