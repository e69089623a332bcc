// An HTTP/1.x request read from the bytes a client sent: the head (request line and headers),
// what the gateway needs of it and nothing more, and how long a body follows it. A body is read
// only with a Content-Length (chunked transfer coding is refused), and only up to a cap.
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
  // Names in lower case; a repeated one keeps the last, but for Content-Length, whose values are
  // joined with ", " so that two that differ are seen (body_size refuses them).
  std::map<std::string, std::string> headers;
  std::string body;  // exactly Content-Length bytes; empty without one
  std::string peer;  // the client's address, for logs: "127.0.0.1", "[::1]"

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

// How many body bytes follow a head, from its Content-Length and Transfer-Encoding.
struct BodySize {
  int status = 0;          // 0: `bytes` follow; else the status to refuse the request with
  std::size_t bytes = 0;
  std::string error;       // why, when status is not 0
};

// 501 for any Transfer-Encoding (chunked is not supported); 400 for a Content-Length that is not
// digits, or two that differ; 413 over `max_body_bytes`; 411 for a POST, PUT or PATCH without a
// Content-Length. Any other method without one has no body.
BodySize body_size(const Request& request, std::size_t max_body_bytes);

// %XX decoding (and '+' as a space when `plus_is_space`, as in a query). False for a '%' not
// followed by two hex digits, or a NUL, decoded ("%00") or sent as it is.
bool percent_decode(std::string_view text, bool plus_is_space, std::string& out);

}  // namespace kerf::server::http
