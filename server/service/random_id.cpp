#include "service/random_id.h"

#include <cstdio>
#include <mutex>
#include <random>

namespace kerf::server {

std::string random_id(const std::string& prefix, int hex_digits) {
  static std::mutex mutex;
  static std::mt19937_64 generator{std::random_device{}()};
  unsigned long long bits = 0;
  {
    std::lock_guard lock(mutex);
    bits = generator();
  }
  if (hex_digits < 16) bits &= (1ULL << (4 * hex_digits)) - 1;
  char digits[17];
  std::snprintf(digits, sizeof digits, "%0*llx", hex_digits, bits);
  return prefix + digits;
}

}  // namespace kerf::server
