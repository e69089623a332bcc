// SHA-256 as FIPS 180-4 defines it: section 4.1.2 (functions), 4.2.2 (constants), 5.1.1
// (padding), 5.3.3 (initial hash value) and 6.2.2 (the hash computation). Big-endian words.
#include "store/sha256.h"

#include <cstddef>

namespace kerf::store {

namespace {

using Word = std::uint32_t;
using State = std::array<Word, 8>;

// 4.2.2: the first 32 bits of the fractional parts of the cube roots of the first 64 primes.
constexpr std::array<Word, 64> kRound = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2,
};

// 5.3.3: the first 32 bits of the fractional parts of the square roots of the first 8 primes.
constexpr State kInitial = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                            0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};

constexpr Word rotr(Word x, int n) { return (x >> n) | (x << (32 - n)); }

// 4.1.2, equations 4.2 to 4.7.
constexpr Word ch(Word x, Word y, Word z) { return (x & y) ^ (~x & z); }
constexpr Word maj(Word x, Word y, Word z) { return (x & y) ^ (x & z) ^ (y & z); }
constexpr Word big_sigma0(Word x) { return rotr(x, 2) ^ rotr(x, 13) ^ rotr(x, 22); }
constexpr Word big_sigma1(Word x) { return rotr(x, 6) ^ rotr(x, 11) ^ rotr(x, 25); }
constexpr Word small_sigma0(Word x) { return rotr(x, 7) ^ rotr(x, 18) ^ (x >> 3); }
constexpr Word small_sigma1(Word x) { return rotr(x, 17) ^ rotr(x, 19) ^ (x >> 10); }

// 6.2.2: one 512-bit block into the running hash value.
void compress(State& h, const std::uint8_t* block) {
  std::array<Word, 64> w;
  for (int t = 0; t < 16; ++t) {
    w[t] = (Word{block[4 * t]} << 24) | (Word{block[4 * t + 1]} << 16) | (Word{block[4 * t + 2]} << 8) |
           Word{block[4 * t + 3]};
  }
  for (int t = 16; t < 64; ++t) {
    w[t] = small_sigma1(w[t - 2]) + w[t - 7] + small_sigma0(w[t - 15]) + w[t - 16];
  }
  Word a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
  for (int t = 0; t < 64; ++t) {
    const Word t1 = hh + big_sigma1(e) + ch(e, f, g) + kRound[t] + w[t];
    const Word t2 = big_sigma0(a) + maj(a, b, c);
    hh = g;
    g = f;
    f = e;
    e = d + t1;
    d = c;
    c = b;
    b = a;
    a = t1 + t2;
  }
  h[0] += a;
  h[1] += b;
  h[2] += c;
  h[3] += d;
  h[4] += e;
  h[5] += f;
  h[6] += g;
  h[7] += hh;
}

}  // namespace

std::array<std::uint8_t, 32> sha256(std::string_view data) {
  State h = kInitial;
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.data());
  const std::size_t n = data.size();

  // Whole blocks straight from the input; only the tail is copied, to be padded.
  std::size_t done = 0;
  for (; n - done >= 64; done += 64) compress(h, bytes + done);

  // 5.1.1: the tail, a 1 bit, zeros, and the message length in bits as a 64-bit big-endian
  // number; one block if the tail leaves room for the 9 bytes, two otherwise.
  std::array<std::uint8_t, 128> tail{};
  const std::size_t rest = n - done;
  for (std::size_t k = 0; k < rest; ++k) tail[k] = bytes[done + k];
  tail[rest] = 0x80;
  const std::size_t tail_size = rest + 9 <= 64 ? 64 : 128;
  const std::uint64_t bits = static_cast<std::uint64_t>(n) * 8;
  for (int k = 0; k < 8; ++k) tail[tail_size - 1 - k] = static_cast<std::uint8_t>(bits >> (8 * k));
  for (std::size_t k = 0; k < tail_size; k += 64) compress(h, tail.data() + k);

  std::array<std::uint8_t, 32> digest;
  for (int k = 0; k < 8; ++k) {
    digest[4 * k] = static_cast<std::uint8_t>(h[k] >> 24);
    digest[4 * k + 1] = static_cast<std::uint8_t>(h[k] >> 16);
    digest[4 * k + 2] = static_cast<std::uint8_t>(h[k] >> 8);
    digest[4 * k + 3] = static_cast<std::uint8_t>(h[k]);
  }
  return digest;
}

std::string sha256_hex(std::string_view data) {
  static constexpr char kHex[] = "0123456789abcdef";
  const std::array<std::uint8_t, 32> digest = sha256(data);
  std::string out;
  out.reserve(64);
  for (std::uint8_t byte : digest) {
    out.push_back(kHex[byte >> 4]);
    out.push_back(kHex[byte & 0xf]);
  }
  return out;
}

}  // namespace kerf::store
