// Feeds bytes, as a client sends them, to the HTTP gateway's request parser: parse_request,
// then body_size for a complete head, and percent_decode on the bytes themselves (with and
// without '+' as a space).
//
// A bug: a crash, undefined behaviour, a hang or any exception (the parser answers with a
// status, it never throws); a complete head longer than the bytes or than the limit; a
// decoded path or query that holds a NUL (percent_decode promises none), or a path not
// starting with '/'; a body size over the cap with status 0.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "http/http_request.h"

namespace http = kerf::server::http;

namespace {

constexpr std::size_t kMaxHead = 1024;  // small, so that the fuzzer meets the limit too
constexpr std::size_t kMaxBody = 4096;

void check_decoded(const std::string& text) {
  if (text.find('\0') != std::string::npos) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const http::ParseResult r = http::parse_request(bytes, kMaxHead);
  if (r.status == http::ParseStatus::kComplete) {
    if (r.head_bytes > bytes.size() || r.head_bytes > kMaxHead) __builtin_trap();
    if (r.request.path.empty() || r.request.path.front() != '/') __builtin_trap();
    check_decoded(r.request.path);
    for (const auto& [key, value] : r.request.query) {
      check_decoded(key);
      check_decoded(value);
    }
    const http::BodySize body = http::body_size(r.request, kMaxBody);
    if (body.status == 0 && body.bytes > kMaxBody) __builtin_trap();
    if (body.status != 0 && body.error.empty()) __builtin_trap();
  }
  for (const bool plus_is_space : {false, true}) {
    std::string out;
    if (http::percent_decode(bytes, plus_is_space, out)) {
      check_decoded(out);
      if (out.size() > bytes.size()) __builtin_trap();
    }
  }
  return 0;
}
