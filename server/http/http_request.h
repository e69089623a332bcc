// An HTTP/1.x request head (request line and headers) read from the bytes a client sent: what
// the gateway needs of it, and nothing more. The gateway only answers GET and HEAD, so a
// request body is never read.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace kerf::server::http {

struct Request {
  std::string method;  // as sent: "GET", "HEAD", "POST", ...
  std::string path;    // percent-decoded, without the query: "/api/jobs/job-1"
  // The query's parameters in order, percent- and '+'-decoded; a key may repeat (?state=A&state=B).
  std::vector<std::pair<std::string, std::string>> query;
  std::map<std::string, std::string> headers;  // names in lower case; a repeated one keeps the last

  // Every value of `key` in the query, in order.
  std::vector<std::string> query_values(std::string_view key) const;
};

enum class ParseStatus {
  kComplete,    // `request` holds it; `head_bytes` bytes of the buffer were the head
  kIncomplete,  // no blank line yet: read more
  kBad,         // not HTTP/1.x: `error` says why (answer 400)
  kTooLarge,    // no end of the head within the size allowed (answer 431)
};

struct ParseResult {
  ParseStatus status = ParseStatus::kIncomplete;
  Request request;
  std::size_t head_bytes = 0;
  std::string error;
};

// Parses the head at the start of `buffer`; a head longer than `max_head_bytes` is kTooLarge.
ParseResult parse_request(std::string_view buffer, std::size_t max_head_bytes = 16 * 1024);

// %XX decoding (and '+' as a space when `plus_is_space`, as in a query). False for a '%' not
// followed by two hex digits, or a decoded NUL.
bool percent_decode(std::string_view text, bool plus_is_space, std::string& out);

}  // namespace kerf::server::http
