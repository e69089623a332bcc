#include "store/page_token.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>

#include "store/store.h"

namespace kerf::store {

namespace {

constexpr char kPrefix[] = "r1.";
constexpr std::size_t kPrefixLength = sizeof(kPrefix) - 1;
constexpr std::size_t kBitsDigits = 16;
constexpr char kJobPrefix[] = "j1.";
constexpr std::size_t kJobPrefixLength = sizeof(kJobPrefix) - 1;
constexpr std::size_t kMaxSeqDigits = 18;  // below 2^63: no overflow while reading it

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

std::string encode_job_page_token(std::int64_t last_seq) { return kJobPrefix + std::to_string(last_seq); }

std::int64_t decode_job_page_token(const std::string& token) {
  const std::size_t digits = token.size() - std::min(token.size(), kJobPrefixLength);
  if (token.compare(0, kJobPrefixLength, kJobPrefix) != 0 || digits == 0 || digits > kMaxSeqDigits) refuse(token);
  std::int64_t seq = 0;
  for (std::size_t k = kJobPrefixLength; k < token.size(); ++k) {
    if (token[k] < '0' || token[k] > '9') refuse(token);
    seq = seq * 10 + (token[k] - '0');
  }
  // One spelling per position, as encode writes it: "j1.007" is not a token of ours.
  if (encode_job_page_token(seq) != token) refuse(token);
  return seq;
}

}  // namespace kerf::store
