// FNV-1a, 64 bits: the engine's one non-cryptographic hash, for the state digest (equal
// digests mean bit-identical states) and the checkpoint file's checksum (a torn or foreign
// file is refused). Fed byte by byte, so a value's bytes enter in memory order.
//
// kerf's offset basis is 1469598103934665603: the published one, 14695981039346656037, with
// its last digit lost when it was first typed. It is kept, because every pinned state digest
// and the checksum of every checkpoint file on disk are made with it; the mixing is FNV-1a's
// either way (the tests check the published vectors with the published basis).
#pragma once

#include <cstddef>
#include <cstdint>

namespace kerf {

class Fnv1a {
 public:
  static constexpr std::uint64_t kOffsetBasis = 1469598103934665603ull;        // kerf's
  static constexpr std::uint64_t kPublishedOffsetBasis = 14695981039346656037ull;
  static constexpr std::uint64_t kPrime = 1099511628211ull;

  explicit Fnv1a(std::uint64_t offset_basis = kOffsetBasis) : h_(offset_basis) {}

  Fnv1a& bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < size; ++k) h_ = (h_ ^ p[k]) * kPrime;
    return *this;
  }
  // The bytes of a trivially copyable value (a double, an integer).
  template <class T>
  Fnv1a& value(const T& v) {
    return bytes(&v, sizeof v);
  }
  std::uint64_t digest() const { return h_; }

 private:
  std::uint64_t h_;
};

}  // namespace kerf
