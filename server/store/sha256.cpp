#include "store/sha256.h"

#include <openssl/evp.h>

#include <stdexcept>

namespace kerf::store {

std::array<std::uint8_t, 32> sha256(std::string_view data) {
  std::array<std::uint8_t, 32> digest{};
  unsigned int size = 0;
  // EVP_Digest: the one-shot form (init, update, final) of the default provider's SHA-256.
  if (EVP_Digest(data.data(), data.size(), digest.data(), &size, EVP_sha256(), nullptr) != 1 ||
      size != digest.size()) {
    throw std::runtime_error("sha256: OpenSSL's EVP_Digest failed");
  }
  return digest;
}

std::string sha256_hex(std::string_view data) {
  static constexpr char kHex[] = "0123456789abcdef";
  const std::array<std::uint8_t, 32> digest = sha256(data);
  std::string hex(2 * digest.size(), '0');
  for (size_t k = 0; k < digest.size(); ++k) {
    hex[2 * k] = kHex[digest[k] >> 4];
    hex[2 * k + 1] = kHex[digest[k] & 0xf];
  }
  return hex;
}

}  // namespace kerf::store
