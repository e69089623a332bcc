#include "world/checkpoint_codec.h"

#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>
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

// Reads what Writer wrote, from bytes that may come from anywhere: every length is checked
// against the bytes left before anything is allocated, and every error names the field.
class Reader {
 public:
  explicit Reader(std::span<const uint8_t> b) : bytes_(b) {}

  template <class T>
  T value(const char* field) {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    take(&v, sizeof(T), field);
    return v;
  }

  // A count of entries of at least `min_entry_bytes` each: no more than the bytes left hold.
  uint64_t count(const char* field, size_t min_entry_bytes) {
    const auto n = value<uint64_t>(field);
    if (n > left() / min_entry_bytes) {
      throw std::invalid_argument("checkpoint: " + std::string(field) + " declares " + std::to_string(n) +
                                  " entries; the " + std::to_string(left()) + " bytes left hold at most " +
                                  std::to_string(left() / min_entry_bytes));
    }
    return n;
  }

  template <class T>
  std::vector<T> values(const char* field) {
    const uint64_t n = count(field, sizeof(T));
    std::vector<T> v(n);
    take(v.data(), n * sizeof(T), field);
    return v;
  }

  // The raw bytes of the next `size` bytes (checked like take).
  std::span<const uint8_t> raw(size_t size, const char* field) {
    check_left(size, field);
    const std::span<const uint8_t> out = bytes_.subspan(at_, size);
    at_ += size;
    return out;
  }

  size_t left() const { return bytes_.size() - at_; }

 private:
  void check_left(size_t size, const char* field) const {
    if (size > left()) {
      throw std::invalid_argument("checkpoint: truncated in " + std::string(field) + " at byte " +
                                  std::to_string(at_) + " (" + std::to_string(size) + " bytes needed, " +
                                  std::to_string(left()) + " left)");
    }
  }
  void take(void* out, size_t size, const char* field) {
    check_left(size, field);
    if (size > 0) std::memcpy(out, bytes_.data() + at_, size);
    at_ += size;
  }
  std::span<const uint8_t> bytes_;
  size_t at_ = 0;
};

// A bool of a ContactPair as stored: its byte must be 0 or 1 before it is read as a bool
// (any other byte is not a value of the type).
void check_bool_byte(std::span<const uint8_t> pair, size_t offset, uint64_t index, const char* member) {
  static_assert(sizeof(bool) == 1);
  const uint8_t b = pair[offset];
  if (b > 1) {
    throw std::invalid_argument("checkpoint: pairs[" + std::to_string(index) + "]." + member + " = " +
                                std::to_string(b) + " is not a bool (0 or 1)");
  }
}

std::vector<ContactPair> read_pairs(Reader& r) {
  static_assert(std::is_trivially_copyable_v<ContactPair> && std::is_standard_layout_v<ContactPair>);
  static_assert(std::is_standard_layout_v<PairParameters>);
  const uint64_t n = r.count("pairs", sizeof(ContactPair));
  std::vector<ContactPair> pairs(n);
  for (uint64_t k = 0; k < n; ++k) {
    const std::span<const uint8_t> b = r.raw(sizeof(ContactPair), "pairs");
    check_bool_byte(b, offsetof(ContactPair, active), k, "active");
    check_bool_byte(b, offsetof(ContactPair, last_sliding), k, "last_sliding");
    check_bool_byte(b, offsetof(ContactPair, parameters) + offsetof(PairParameters, clamp_tensile_normal_force), k,
                    "parameters.clamp_tensile_normal_force");
    std::memcpy(static_cast<void*>(&pairs[k]), b.data(), sizeof(ContactPair));
  }
  return pairs;
}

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
  if (r.value<uint64_t>("magic") != kMagic) throw std::invalid_argument("checkpoint: not a kerf checkpoint");
  const auto version = r.value<uint32_t>("version");
  if (version != kVersion) {
    throw std::invalid_argument("checkpoint: version = " + std::to_string(version) + " was written by another version; this build reads " +
                                std::to_string(kVersion));
  }
  WorldCheckpoint c;
  c.time = r.value<double>("time");
  c.steps = r.value<long long>("steps");
  c.q = r.values<double>("q");
  c.v = r.values<double>("v");
  c.a = r.values<double>("a");
  c.integrator_state = r.values<double>("integrator_state");
  c.pairs = read_pairs(r);
  c.q_at_build = r.values<double>("q_at_build");
  c.rebuilds = r.value<long long>("rebuilds");
  c.ledger = r.value<EnergyLedger>("ledger");
  c.max_error = r.value<StepErrorEstimate>("max_error");
  c.max_overlap_fraction = r.value<double>("max_overlap_fraction");
  // A shape is its count and at least 3 vertices.
  const uint64_t shapes = r.count("fixed_shapes", sizeof(uint64_t) + kMinPolygonVertices * sizeof(Vec2));
  c.fixed_shapes.reserve(shapes);
  for (uint64_t k = 0; k < shapes; ++k) {
    const std::vector<Vec2> v = r.values<Vec2>("fixed_shapes");
    c.fixed_shapes.push_back(ConvexPolygon::validated(v, "checkpoint: fixed_shapes[" + std::to_string(k) + "]"));
  }
  c.active = r.values<char>("active");
  const uint64_t observers = r.count("observer_states", sizeof(uint64_t));
  c.observer_states.reserve(observers);
  for (uint64_t k = 0; k < observers; ++k) c.observer_states.push_back(r.values<double>("observer_states"));
  if (r.left() != 0) {
    throw std::invalid_argument("checkpoint: " + std::to_string(r.left()) + " bytes follow its end (" +
                                std::to_string(bytes.size()) + " bytes in all)");
  }
  return c;
}

}  // namespace kerf
