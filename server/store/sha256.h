// SHA-256 (FIPS 180-4) of a byte string, by OpenSSL's libcrypto (already in the server
// through gRPC): the result-cache key is the SHA-256 of the scene's canonical text.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace kerf::store {

std::array<std::uint8_t, 32> sha256(std::string_view data);
std::string sha256_hex(std::string_view data);  // 64 lowercase hex digits

}  // namespace kerf::store
