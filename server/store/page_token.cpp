#include "store/page_token.h"

#include <bit>
#include <cstdint>
#include <cstdio>

#include "store/store.h"

namespace kerf::store {

namespace {

constexpr char kPrefix[] = "r1.";
constexpr std::size_t kPrefixLength = sizeof(kPrefix) - 1;
constexpr std::size_t kBitsDigits = 16;

[[noreturn]] void refuse(const std::string& token) {
  throw QueryError("page_token '" + token +
                   "' is not a token this server gave: pass the next_page_token of the previous "
                   "answer as it came, or none for the first page");
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

std::string encode_page_token(const PagePosition& last_row) {
  char bits[kBitsDigits + 1];
  std::snprintf(bits, sizeof bits, "%016llx",
                static_cast<unsigned long long>(std::bit_cast<std::uint64_t>(last_row.finished_unix_s)));
  return kPrefix + std::string(bits) + "." + last_row.hash;
}

PagePosition decode_page_token(const std::string& token) {
  const std::size_t hash_at = kPrefixLength + kBitsDigits + 1;
  if (token.size() <= hash_at || token.compare(0, kPrefixLength, kPrefix) != 0 || token[hash_at - 1] != '.') {
    refuse(token);
  }
  std::uint64_t bits = 0;
  for (std::size_t k = kPrefixLength; k < kPrefixLength + kBitsDigits; ++k) {
    const int digit = hex_value(token[k]);
    if (digit < 0) refuse(token);
    bits = bits << 4 | static_cast<std::uint64_t>(digit);
  }
  return {std::bit_cast<double>(bits), token.substr(hash_at)};
}

}  // namespace kerf::store
