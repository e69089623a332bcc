#include "service/random_id.h"

#include <sys/random.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace kerf::server {

std::string random_id(std::string_view prefix) {
  std::uint8_t bits[16];
  std::size_t got = 0;
  while (got < sizeof bits) {
    const ssize_t n = ::getrandom(bits + got, sizeof bits - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(std::string("getrandom: ") + std::strerror(errno));
    got += static_cast<std::size_t>(n);
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id(prefix);
  for (const std::uint8_t b : bits) {
    id.push_back(kHex[b >> 4]);
    id.push_back(kHex[b & 0xf]);
  }
  return id;
}

bool is_job_id(std::string_view id) {
  constexpr std::string_view kPrefix = "job-";
  if (id.substr(0, kPrefix.size()) != kPrefix) return false;
  const std::string_view digits = id.substr(kPrefix.size());
  if (digits.size() < 12 || digits.size() > 32) return false;
  for (const char c : digits) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

}  // namespace kerf::server
