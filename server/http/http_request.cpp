#include "http/http_request.h"

#include <algorithm>
#include <cctype>

namespace kerf::server::http {

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

// A method is a token of upper-case letters (RFC 9110 allows more; no client of ours sends it).
bool is_method(std::string_view method) {
  return !method.empty() && method.size() <= 16 &&
         std::all_of(method.begin(), method.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
}

bool parse_query(std::string_view text, Request& request) {
  while (!text.empty()) {
    const std::size_t amp = text.find('&');
    const std::string_view item = text.substr(0, amp);
    text = amp == std::string_view::npos ? std::string_view{} : text.substr(amp + 1);
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    std::string key, value;
    if (!percent_decode(item.substr(0, eq), true, key)) return false;
    if (eq != std::string_view::npos && !percent_decode(item.substr(eq + 1), true, value)) return false;
    request.query.emplace_back(std::move(key), std::move(value));
  }
  return true;
}

ParseResult bad(std::string why) {
  ParseResult r;
  r.status = ParseStatus::kBad;
  r.error = std::move(why);
  return r;
}

}  // namespace

std::vector<std::string> Request::query_values(std::string_view key) const {
  std::vector<std::string> out;
  for (const auto& [k, v] : query) {
    if (k == key) out.push_back(v);
  }
  return out;
}

bool percent_decode(std::string_view text, bool plus_is_space, std::string& out) {
  out.clear();
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c == '%') {
      const int hi = i + 1 < text.size() ? hex_digit(text[i + 1]) : -1;
      const int lo = i + 2 < text.size() ? hex_digit(text[i + 2]) : -1;
      if (hi < 0 || lo < 0) return false;
      c = static_cast<char>(hi * 16 + lo);
      if (c == '\0') return false;
      i += 2;
    } else if (c == '+' && plus_is_space) {
      c = ' ';
    } else if (c == '\0') {
      return false;  // a NUL sent as it is, no more welcome than "%00"
    }
    out.push_back(c);
  }
  return true;
}

ParseResult parse_request(std::string_view buffer, std::size_t max_head_bytes) {
  // Lines end in CRLF; a bare LF is accepted too (RFC 9112 section 2.2 allows it).
  std::size_t end = buffer.find("\r\n\r\n");
  std::size_t terminator = 4;
  if (const std::size_t lf = buffer.find("\n\n"); lf != std::string_view::npos && lf < end) {
    end = lf;
    terminator = 2;
  }
  if (end == std::string_view::npos) {
    ParseResult r;
    r.status = buffer.size() > max_head_bytes ? ParseStatus::kTooLarge : ParseStatus::kIncomplete;
    return r;
  }
  if (end + terminator > max_head_bytes) {
    ParseResult r;
    r.status = ParseStatus::kTooLarge;
    return r;
  }

  std::vector<std::string_view> lines;
  std::string_view head = buffer.substr(0, end);
  while (true) {
    const std::size_t nl = head.find('\n');
    std::string_view line = head.substr(0, nl);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    if (nl == std::string_view::npos) break;
    head.remove_prefix(nl + 1);
  }

  // The request line: METHOD SP TARGET SP HTTP/1.x
  const std::string_view line = lines.front();
  const std::size_t sp1 = line.find(' ');
  const std::size_t sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos || line.find(' ', sp2 + 1) != std::string_view::npos) {
    return bad("the request line is not METHOD TARGET HTTP/1.x");
  }
  ParseResult r;
  r.request.method = std::string(line.substr(0, sp1));
  const std::string_view target = line.substr(sp1 + 1, sp2 - sp1 - 1);
  const std::string_view version = line.substr(sp2 + 1);
  if (!is_method(r.request.method)) return bad("the method is not a token of capital letters");
  if (version != "HTTP/1.1" && version != "HTTP/1.0") return bad("the version is not HTTP/1.0 or HTTP/1.1");
  if (target.empty() || target.front() != '/') return bad("the target is not a path starting with '/'");
  const std::size_t question = target.find('?');
  if (!percent_decode(target.substr(0, question), false, r.request.path)) {
    return bad("the path has a bad percent escape or a NUL");
  }
  if (question != std::string_view::npos && !parse_query(target.substr(question + 1), r.request)) {
    return bad("the query has a bad percent escape or a NUL");
  }

  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::size_t colon = lines[k].find(':');
    if (colon == std::string_view::npos || colon == 0) return bad("a header line has no name");
    const std::string_view name = lines[k].substr(0, colon);
    if (name.find_first_of(" \t") != std::string_view::npos) return bad("a header name holds white space");
    const std::string key = lower(name);
    const std::string_view value = trim(lines[k].substr(colon + 1));
    auto [at, inserted] = r.request.headers.try_emplace(key, value);
    if (inserted) continue;
    if (key == "content-length") {
      at->second.append(", ").append(value);  // a list, as RFC 9110 section 5.3 combines them
    } else {
      at->second.assign(value);
    }
  }
  r.status = ParseStatus::kComplete;
  r.head_bytes = end + terminator;
  return r;
}

BodySize body_size(const Request& request, std::size_t max_body_bytes) {
  BodySize size;
  const auto refuse = [&size](int status, std::string why) {
    size.status = status;
    size.error = std::move(why);
    return size;
  };
  if (request.headers.contains("transfer-encoding")) {
    return refuse(501, "Transfer-Encoding is not supported: send the body with a Content-Length");
  }
  const auto found = request.headers.find("content-length");
  if (found == request.headers.end()) {
    if (request.method == "POST" || request.method == "PUT" || request.method == "PATCH") {
      std::string why = "a ";
      why.append(request.method).append(" needs a Content-Length");
      return refuse(411, std::move(why));
    }
    return size;
  }
  // "5" or, from repeated headers or a list, "5, 5": every item digits, and all the same.
  std::string_view items = found->second;
  std::string_view first;
  while (true) {
    const std::size_t comma = items.find(',');
    const std::string_view item = trim(items.substr(0, comma));
    if (item.empty() || !std::all_of(item.begin(), item.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      return refuse(400, "the Content-Length is not a number of bytes");
    }
    if (first.empty()) {
      first = item;
    } else if (item != first) {
      return refuse(400, "two different Content-Length values");
    }
    if (comma == std::string_view::npos) break;
    items.remove_prefix(comma + 1);
  }
  while (first.size() > 1 && first.front() == '0') first.remove_prefix(1);
  // More than 18 digits is over any cap, and would overflow.
  std::size_t bytes = 0;
  const bool huge = first.size() > 18;
  if (!huge) {
    for (const char c : first) bytes = bytes * 10 + static_cast<std::size_t>(c - '0');
  }
  if (huge || bytes > max_body_bytes) {
    std::string why = "the request body is over ";
    why.append(std::to_string(max_body_bytes)).append(" bytes");
    return refuse(413, std::move(why));
  }
  size.bytes = bytes;
  return size;
}

}  // namespace kerf::server::http
