// How numbers and times are spelled: exact where a program reads them (JSON, CSV), short
// where a person does (tables, the progress line).
#pragma once

#include <cstdint>
#include <string>

namespace kerf::client {

// The shortest text that reads back as the same double (std::to_chars): "0.1", "1e-05",
// "-0" stays "-0". Non-finite values come out as "nan", "inf", "-inf"; callers that write
// JSON turn those into null.
std::string shortest(double x);
std::string shortest(std::int64_t x);

// Four significant digits for people: "9.2e-05", "10", "1.235e+05".
std::string compact(double x);

// A unix time as UTC, ISO 8601 to the second ("2024-05-01T12:00:00Z"); "-" for 0 (not yet).
std::string utc_time(double unix_s);

}  // namespace kerf::client
