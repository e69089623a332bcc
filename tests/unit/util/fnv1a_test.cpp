// FNV-1a 64 against the published test vectors (Fowler, Noll and Vo's reference table) and
// the two ways of feeding it: a value's bytes, and bytes in pieces, give one hash.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "util/fnv1a.h"

namespace kerf {
namespace {

std::uint64_t of(const std::string& s, std::uint64_t basis = Fnv1a::kOffsetBasis) {
  return Fnv1a(basis).bytes(s.data(), s.size()).digest();
}

TEST(Fnv1a, PublishedVectorsWithThePublishedBasis) {
  const std::uint64_t basis = Fnv1a::kPublishedOffsetBasis;
  EXPECT_EQ(of("", basis), 0xcbf29ce484222325ull);
  EXPECT_EQ(of("a", basis), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(of("foobar", basis), 0x85944171f73967e8ull);
}

// kerf's basis (fnv1a.h says why it is not the published one): the empty string hashes to
// it, and one byte is one xor and one multiplication by the prime, modulo 2^64.
TEST(Fnv1a, KerfsBasis) {
  EXPECT_EQ(of(""), 1469598103934665603ull);
  EXPECT_EQ(of("a"), (1469598103934665603ull ^ 0x61u) * 1099511628211ull);
}

TEST(Fnv1a, PiecesAndValuesHashAsTheirBytesInOrder) {
  EXPECT_EQ(Fnv1a().bytes("foo", 3).bytes("bar", 3).digest(), of("foobar"));
  const double x = -1.25;
  char raw[sizeof x];
  std::memcpy(raw, &x, sizeof x);
  EXPECT_EQ(Fnv1a().value(x).digest(), of(std::string(raw, sizeof x)));
  EXPECT_NE(Fnv1a().value(x).digest(), Fnv1a().value(-x).digest());
}

}  // namespace
}  // namespace kerf
