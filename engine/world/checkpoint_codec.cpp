#include "world/checkpoint_codec.h"

#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace kerf {

namespace {

constexpr uint64_t kMagic = 0x6b6572662d636b70ull;  // "kerf-ckp"
constexpr uint32_t kVersion = 2;  // 2: plastic contact history, plastic energy (kerf-model-3)

class Writer {
 public:
  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  template <class T>
  void values(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    value(static_cast<uint64_t>(v.size()));
    const auto* p = reinterpret_cast<const uint8_t*>(v.data());
    bytes.insert(bytes.end(), p, p + v.size() * sizeof(T));
  }
  std::vector<uint8_t> bytes;
};

class Reader {
 public:
  explicit Reader(std::span<const uint8_t> b) : bytes_(b) {}
  template <class T>
  T value() {
    T v;
    take(&v, sizeof(T));
    return v;
  }
  template <class T>
  std::vector<T> values() {
    const auto n = value<uint64_t>();
    if (n > bytes_.size()) throw std::invalid_argument("checkpoint: corrupt length");
    std::vector<T> v(n);
    take(v.data(), n * sizeof(T));
    return v;
  }

 private:
  void take(void* out, size_t size) {
    if (at_ + size > bytes_.size()) throw std::invalid_argument("checkpoint: truncated");
    std::memcpy(out, bytes_.data() + at_, size);
    at_ += size;
  }
  std::span<const uint8_t> bytes_;
  size_t at_ = 0;
};

}  // namespace

std::vector<uint8_t> encode_checkpoint(const WorldCheckpoint& c) {
  Writer w;
  w.value(kMagic);
  w.value(kVersion);
  w.value(c.time);
  w.value(c.steps);
  w.values(c.q);
  w.values(c.v);
  w.values(c.a);
  w.values(c.integrator_state);
  w.values(c.pairs);
  w.values(c.q_at_build);
  w.value(c.rebuilds);
  w.value(c.ledger);
  w.value(c.max_error);
  w.value(c.max_overlap_fraction);
  w.value(static_cast<uint64_t>(c.fixed_shapes.size()));
  for (const ConvexPolygon& p : c.fixed_shapes) w.values(std::vector<Vec2>(p.begin(), p.end()));
  w.values(c.active);
  w.value(static_cast<uint64_t>(c.observer_states.size()));
  for (const auto& s : c.observer_states) w.values(s);
  return std::move(w.bytes);
}

WorldCheckpoint decode_checkpoint(std::span<const uint8_t> bytes) {
  Reader r(bytes);
  if (r.value<uint64_t>() != kMagic) throw std::invalid_argument("checkpoint: not a kerf checkpoint");
  if (r.value<uint32_t>() != kVersion) throw std::invalid_argument("checkpoint: written by another version");
  WorldCheckpoint c;
  c.time = r.value<double>();
  c.steps = r.value<long long>();
  c.q = r.values<double>();
  c.v = r.values<double>();
  c.a = r.values<double>();
  c.integrator_state = r.values<double>();
  c.pairs = r.values<ContactPair>();
  c.q_at_build = r.values<double>();
  c.rebuilds = r.value<long long>();
  c.ledger = r.value<EnergyLedger>();
  c.max_error = r.value<StepErrorEstimate>();
  c.max_overlap_fraction = r.value<double>();
  for (auto n = r.value<uint64_t>(); n > 0; --n) {
    const std::vector<Vec2> v = r.values<Vec2>();
    c.fixed_shapes.push_back(ConvexPolygon::trusted(v));
  }
  c.active = r.values<char>();
  for (auto n = r.value<uint64_t>(); n > 0; --n) c.observer_states.push_back(r.values<double>());
  return c;
}

}  // namespace kerf
