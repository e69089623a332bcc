// Ids for jobs and leases: 128 bits from the operating system (getrandom), so that ids from
// servers sharing a database, or a server restarted, never collide, and a lease id cannot be
// guessed from the ones seen before.
#pragma once

#include <string>
#include <string_view>

namespace kerf::server {

// `prefix` and 32 lowercase hexadecimal digits: "job-", "lease-".
std::string random_id(std::string_view prefix);

// A job id of this server's form: "job-" and 12 (before ids had 128 bits) to 32 lowercase
// hexadecimal digits. What a worker checks before it names a file with one.
bool is_job_id(std::string_view id);

}  // namespace kerf::server
