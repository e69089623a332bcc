// The fracture module's state in checkpoints: written as numbers, read back from numbers that
// may come from anywhere. Every count, index and flag is checked against the world it is
// restored into before anything is allocated or replaced.
#include <cmath>
#include <stdexcept>
#include <string>

#include "kerf/util/format.h"
#include "physics/fracture/fracture_module.h"
#include "world/world.h"

namespace kerf {

namespace {

// Integers travel as doubles, exact below 2^53.
constexpr double kLargestWhole = 9007199254740992.0;  // 2^53

// The saved numbers read in order, each checked as it is taken.
class StateReader {
 public:
  explicit StateReader(std::span<const double> s) : s_(s) {}

  double number(const std::string& field) {
    if (k_ >= s_.size()) {
      throw std::invalid_argument("checkpoint: fracture state is truncated at " + field + " (value " +
                                  std::to_string(k_) + " of " + std::to_string(s_.size()) + ")");
    }
    const double x = s_[k_++];
    if (!std::isfinite(x)) fail(field, x, "a finite number");
    return x;
  }
  double non_negative(const std::string& field) {
    const double x = number(field);
    if (!(x >= 0.0)) fail(field, x, "[0, inf)");
    return x;
  }
  // A whole number in [lo, hi].
  double whole(const std::string& field, double lo, double hi) {
    const double x = number(field);
    if (!(x == std::floor(x) && x >= lo && x <= hi)) {
      fail(field, x, "a whole number in [" + format_number(lo) + ", " + format_number(hi) + "]");
    }
    return x;
  }
  bool flag(const std::string& field) { return whole(field, 0.0, 1.0) != 0.0; }
  // A count of entries of `entry_size` numbers each: no more than the numbers left hold.
  size_t count(const std::string& field, size_t entry_size) {
    return static_cast<size_t>(whole(field, 0.0, static_cast<double>(left() / entry_size)));
  }
  Vec2 point(const std::string& field) {
    const double x = number(field + ".x");
    return {x, number(field + ".y")};
  }
  size_t left() const { return s_.size() - k_; }

 private:
  [[noreturn]] static void fail(const std::string& field, double x, const std::string& allowed) {
    throw std::invalid_argument("checkpoint: fracture state " + field + " = " + format_number(x) +
                                " is out of range; allowed " + allowed);
  }
  std::span<const double> s_;
  size_t k_ = 0;
};

constexpr size_t kEventValues = 8;
constexpr size_t kEpisodeValues = 14;
constexpr size_t kGrainMemoryValues = 13;

}  // namespace

// The state as numbers: removed area, peak force, the event log, then every episode, then the
// grains' memories. Integers travel as doubles (exact below 2^53).
std::vector<double> FractureModule::save_state() const {
  std::vector<double> s = {removed_area_, peak_normal_force_, static_cast<double>(events_.size())};
  for (const RemovalEvent& e : events_) {
    s.insert(s.end(), {e.time, e.x, e.normal_force, e.lateral_length, e.lateral_depth, e.median_depth,
                       e.removed_area, static_cast<double>(e.grain)});
  }
  s.push_back(static_cast<double>(episodes_.size()));
  for (const auto& [key, e] : episodes_) {
    const FractureEventRule::Memory m = e.rule.memory();
    s.insert(s.end(), {static_cast<double>(key.first), static_cast<double>(key.second), e.peak_point.x,
                       e.peak_point.y, e.peak_normal.x, e.peak_normal.y, static_cast<double>(e.seen_at),
                       m.in_contact ? 1.0 : 0.0, m.peak_updated ? 1.0 : 0.0, static_cast<double>(m.step), m.peak,
                       static_cast<double>(m.peak_step), m.fired_peak, static_cast<double>(m.events)});
  }
  // The grains' rules: only those with something to remember (before the first step after a
  // restore, the memories restored).
  std::vector<std::pair<size_t, GrainEventRule::Memory>> remembered = pending_grain_memories_;
  for (size_t k = 0; k < grain_rules_.size(); ++k) {
    if (!grain_rules_[k].idle()) remembered.emplace_back(static_cast<size_t>(grains_[k]), grain_rules_[k].memory());
  }
  s.push_back(static_cast<double>(remembered.size()));
  for (const auto& [g, m] : remembered) {
    s.insert(s.end(), {static_cast<double>(g), m.in_episode ? 1.0 : 0.0, m.spent ? 1.0 : 0.0, m.peak,
                       m.peak_point.x, m.peak_point.y, m.peak_normal.x, m.peak_normal.y, m.event_point.x,
                       m.event_point.y, m.event_tangent.x, m.event_tangent.y, m.rearm_distance});
  }
  return s;
}

FractureModule::SavedState FractureModule::read_state(std::span<const double> s, const World& world) const {
  StateReader r(s);
  const double bodies = world.body_count();
  // A grain is a free body of the world: what the rules and the log refer to.
  const auto grain = [&](const std::string& field) {
    const int g = static_cast<int>(r.whole(field, 0.0, bodies - 1.0));
    if (world.spec(g).kind != BodyKind::kFree) {
      throw std::invalid_argument("checkpoint: fracture state " + field + " = " + std::to_string(g) +
                                  " is not a grain (a free body) of this world");
    }
    return g;
  };
  SavedState out;
  out.removed_area = r.non_negative("removed_area");
  out.peak_normal_force = r.non_negative("peak_normal_force");
  const size_t events = r.count("events (count)", kEventValues);
  out.events.reserve(events);
  for (size_t k = 0; k < events; ++k) {
    const std::string at = "events[" + std::to_string(k) + "].";
    RemovalEvent e;
    e.time = r.non_negative(at + "time");
    e.x = r.number(at + "x");
    e.normal_force = r.non_negative(at + "normal_force");
    e.lateral_length = r.non_negative(at + "lateral_length");
    e.lateral_depth = r.non_negative(at + "lateral_depth");
    e.median_depth = r.non_negative(at + "median_depth");
    e.removed_area = r.non_negative(at + "removed_area");
    e.grain = grain(at + "grain");
    out.events.push_back(e);
  }
  const size_t episodes = r.count("episodes (count)", kEpisodeValues);
  for (size_t k = 0; k < episodes; ++k) {
    const std::string at = "episodes[" + std::to_string(k) + "].";
    const int slot = static_cast<int>(r.whole(at + "slot", first_slot_, first_slot_ + slots_ - 1.0));
    const int g = grain(at + "grain");
    Episode e{FractureEventRule(settings_.events), {}, {}, 0};
    e.peak_point = r.point(at + "peak_point");
    e.peak_normal = r.point(at + "peak_normal");
    e.seen_at = static_cast<int64_t>(r.whole(at + "seen_at", 0.0, kLargestWhole));
    FractureEventRule::Memory m;
    m.in_contact = r.flag(at + "in_contact");
    m.peak_updated = r.flag(at + "peak_updated");
    m.step = static_cast<int64_t>(r.whole(at + "step", -kLargestWhole, kLargestWhole));
    m.peak = r.number(at + "peak");
    m.peak_step = static_cast<int64_t>(r.whole(at + "peak_step", -kLargestWhole, kLargestWhole));
    m.fired_peak = r.number(at + "fired_peak");
    m.events = static_cast<int>(r.whole(at + "events", 0.0, 2147483647.0));
    e.rule.restore(m);
    if (!out.episodes.emplace(std::make_pair(slot, g), e).second) {
      throw std::invalid_argument("checkpoint: fracture state " + at + " (slot " + std::to_string(slot) + ", grain " +
                                  std::to_string(g) + ") is an episode already given");
    }
  }
  const size_t memories = r.count("grain memories (count)", kGrainMemoryValues);
  out.grain_memories.reserve(memories);
  for (size_t k = 0; k < memories; ++k) {
    const std::string at = "grain_memories[" + std::to_string(k) + "].";
    const auto g = static_cast<size_t>(grain(at + "grain"));
    GrainEventRule::Memory m;
    m.in_episode = r.flag(at + "in_episode");
    m.spent = r.flag(at + "spent");
    m.peak = r.number(at + "peak");
    m.peak_point = r.point(at + "peak_point");
    m.peak_normal = r.point(at + "peak_normal");
    m.event_point = r.point(at + "event_point");
    m.event_tangent = r.point(at + "event_tangent");
    m.rearm_distance = r.non_negative(at + "rearm_distance");
    out.grain_memories.emplace_back(g, m);
  }
  if (r.left() != 0) {
    throw std::invalid_argument("checkpoint: fracture state has " + std::to_string(r.left()) +
                                " values after its end (" + std::to_string(s.size()) + " in all)");
  }
  return out;
}

void FractureModule::check_state(std::span<const double> s, const World& world) const { read_state(s, world); }

void FractureModule::restore_state(std::span<const double> s, const World& world) {
  SavedState saved = read_state(s, world);
  removed_area_ = saved.removed_area;
  peak_normal_force_ = saved.peak_normal_force;
  events_ = std::move(saved.events);
  episodes_ = std::move(saved.episodes);
  // The grain rules are made (idle) at the first step; a checkpoint brings their memories.
  grain_rules_.clear();
  grains_.clear();
  grain_slot_.clear();
  loads_.clear();
  pending_grain_memories_ = std::move(saved.grain_memories);
}

}  // namespace kerf
