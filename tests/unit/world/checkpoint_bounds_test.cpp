// A checkpoint from outside is checked against the world it restores into: crafted bytes (a
// shape too large for a polygon, indices past the bodies, wrong lengths, giant length fields,
// truncations, flipped bytes) give std::invalid_argument naming the field, never a crash, and
// a refused checkpoint leaves the world as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "cases/shear_cell.h"
#include "harsh_kerf.h"
#include "world/checkpoint_codec.h"

namespace kerf {
namespace {

ShearCell small_cell() {
  ShearCellSpec spec;
  spec.grains = 16;
  spec.periodic = false;  // fixed side walls: fixed bodies besides the floor
  return make_shear_cell(spec);
}

// Where the encoder put each part of a checkpoint (checkpoint_codec.cpp writes them in this order).
struct Layout {
  size_t q_count = 0, integrator_count = 0, pairs_count = 0, pairs = 0, fixed_shapes_count = 0;
  std::vector<size_t> shape;  // each fixed shape's count
  size_t active_count = 0, observers_count = 0;
};

Layout layout_of(const WorldCheckpoint& c) {
  Layout l;
  size_t at = sizeof(uint64_t) + sizeof(uint32_t) + sizeof(double) + sizeof(long long);
  l.q_count = at;
  at += 3 * (sizeof(uint64_t) + c.q.size() * sizeof(double));
  l.integrator_count = at;
  at += sizeof(uint64_t) + c.integrator_state.size() * sizeof(double);
  l.pairs_count = at;
  l.pairs = at + sizeof(uint64_t);
  at = l.pairs + c.pairs.size() * sizeof(ContactPair);
  at += sizeof(uint64_t) + c.q_at_build.size() * sizeof(double);
  at += sizeof(long long) + sizeof(EnergyLedger) + sizeof(StepErrorEstimate) + sizeof(double);
  l.fixed_shapes_count = at;
  at += sizeof(uint64_t);
  for (const ConvexPolygon& p : c.fixed_shapes) {
    l.shape.push_back(at);
    at += sizeof(uint64_t) + static_cast<size_t>(p.size()) * sizeof(Vec2);
  }
  l.active_count = at;
  at += sizeof(uint64_t) + c.active.size();
  l.observers_count = at;
  return l;
}

void put_u64(std::vector<uint8_t>& bytes, size_t at, uint64_t x) { std::memcpy(bytes.data() + at, &x, sizeof x); }

// Shape `k` of the bytes replaced by these vertices.
std::vector<uint8_t> with_shape(const std::vector<uint8_t>& bytes, const WorldCheckpoint& c, size_t k,
                                const std::vector<Vec2>& vertices) {
  const Layout l = layout_of(c);
  const size_t begin = l.shape[k];
  const size_t end = begin + sizeof(uint64_t) + static_cast<size_t>(c.fixed_shapes[k].size()) * sizeof(Vec2);
  std::vector<uint8_t> out(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(begin));
  out.resize(begin + sizeof(uint64_t) + vertices.size() * sizeof(Vec2));
  put_u64(out, begin, vertices.size());
  std::memcpy(out.data() + begin + sizeof(uint64_t), vertices.data(), vertices.size() * sizeof(Vec2));
  out.insert(out.end(), bytes.begin() + static_cast<std::ptrdiff_t>(end), bytes.end());
  return out;
}

// The message of the std::invalid_argument that restoring these bytes gives ("" if none).
std::string refusal(World& world, std::span<const uint8_t> bytes) {
  try {
    world.restore(decode_checkpoint(bytes));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string refusal(World& world, const WorldCheckpoint& c) {
  try {
    world.restore(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

class CheckpointBounds : public ::testing::Test {
 protected:
  void SetUp() override {
    World a(cell_.bodies, cell_.options);
    for (int k = 0; k < 600; ++k) a.step();
    taken_ = a.checkpoint();
    bytes_ = encode_checkpoint(taken_);
    taken_digest_ = a.state_digest();
    ASSERT_FALSE(taken_.pairs.empty());
  }
  std::unique_ptr<World> fresh() const { return std::make_unique<World>(cell_.bodies, cell_.options); }

  ShearCell cell_ = small_cell();
  WorldCheckpoint taken_;
  std::vector<uint8_t> bytes_;
  uint64_t taken_digest_ = 0;
};

TEST_F(CheckpointBounds, AGoodCheckpointRestoresToTheSameDigest) {
  std::unique_ptr<World> b = fresh();
  b->restore(decode_checkpoint(bytes_));
  EXPECT_EQ(b->state_digest(), taken_digest_);
  EXPECT_EQ(encode_checkpoint(b->checkpoint()), bytes_);
}

TEST_F(CheckpointBounds, AFixedShapeOf2048VerticesIsRefusedNamingItsCount) {
  ASSERT_EQ(cell_.bodies[0].kind, BodyKind::kFixed);
  std::vector<Vec2> many(2048);
  for (size_t v = 0; v < many.size(); ++v) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(v) / static_cast<double>(many.size());
    many[v] = {1e-3 * std::cos(a), 1e-3 * std::sin(a)};  // convex and counter-clockwise: only too many
  }
  std::unique_ptr<World> b = fresh();
  const uint64_t before = b->state_digest();
  const std::string message = refusal(*b, with_shape(bytes_, taken_, 0, many));
  EXPECT_NE(message.find("fixed_shapes[0]"), std::string::npos) << message;
  EXPECT_NE(message.find("has 2048 vertices; allowed 3 to 16"), std::string::npos) << message;
  EXPECT_EQ(b->state_digest(), before);
}

TEST_F(CheckpointBounds, ANonConvexShapeIsRefused) {
  const std::vector<Vec2> dart = {{0.0, 0.0}, {1e-3, 0.0}, {2e-4, 2e-4}, {0.0, 1e-3}};
  std::unique_ptr<World> b = fresh();
  const std::string message = refusal(*b, with_shape(bytes_, taken_, 0, dart));
  EXPECT_NE(message.find("fixed_shapes[0]"), std::string::npos) << message;
  // The same shape in a checkpoint built in memory is refused by restore itself.
  WorldCheckpoint c = taken_;
  c.fixed_shapes[0] = ConvexPolygon::trusted(dart);
  const std::string direct = refusal(*b, c);
  EXPECT_NE(direct.find("fixed_shapes[0]"), std::string::npos) << direct;
}

TEST_F(CheckpointBounds, PairIndicesMustBeBodiesOfTheWorldInOrder) {
  const int n = static_cast<int>(cell_.bodies.size());
  std::unique_ptr<World> b = fresh();
  const uint64_t before = b->state_digest();
  WorldCheckpoint past = taken_;
  past.pairs[0].j = n;
  const std::string message = refusal(*b, encode_checkpoint(past));
  EXPECT_NE(message.find("pairs[0].j = " + std::to_string(n) + " is out of range; allowed [0, " +
                         std::to_string(n - 1) + "]"),
            std::string::npos)
      << message;
  WorldCheckpoint negative = taken_;
  negative.pairs[0].i = -1;
  EXPECT_NE(refusal(*b, encode_checkpoint(negative)).find("pairs[0].i = -1"), std::string::npos);
  WorldCheckpoint same = taken_;
  same.pairs[0].j = same.pairs[0].i;
  EXPECT_NE(refusal(*b, encode_checkpoint(same)).find("i must be below j"), std::string::npos);
  if (taken_.pairs.size() >= 2) {
    WorldCheckpoint swapped = taken_;
    std::swap(swapped.pairs[0], swapped.pairs[1]);
    EXPECT_NE(refusal(*b, encode_checkpoint(swapped)).find("does not follow pairs[0]"), std::string::npos);
  }
  EXPECT_EQ(b->state_digest(), before);
}

TEST_F(CheckpointBounds, ArraysMustHaveTheWorldsLengths) {
  std::unique_ptr<World> b = fresh();
  const size_t dofs = 3 * cell_.bodies.size();
  WorldCheckpoint short_q = taken_;
  short_q.q.pop_back();
  EXPECT_NE(refusal(*b, encode_checkpoint(short_q)).find("q has " + std::to_string(dofs - 1) + " entries"),
            std::string::npos);
  WorldCheckpoint long_v = taken_;
  long_v.v.push_back(0.0);
  EXPECT_NE(refusal(*b, encode_checkpoint(long_v)).find("v has " + std::to_string(dofs + 1) + " entries"),
            std::string::npos);
  WorldCheckpoint short_build = taken_;
  short_build.q_at_build.resize(3);
  EXPECT_NE(refusal(*b, encode_checkpoint(short_build)).find("q_at_build has 3 entries"), std::string::npos);
  WorldCheckpoint integrator = taken_;
  integrator.integrator_state.pop_back();
  EXPECT_NE(refusal(*b, encode_checkpoint(integrator)).find("integrator_state has"), std::string::npos);
  WorldCheckpoint active = taken_;
  active.active.pop_back();
  EXPECT_NE(refusal(*b, encode_checkpoint(active)).find("active has"), std::string::npos);
  WorldCheckpoint observers = taken_;
  observers.observer_states.push_back({1.0});
  EXPECT_NE(refusal(*b, encode_checkpoint(observers)).find("observer_states has 1 entries"), std::string::npos);
}

TEST_F(CheckpointBounds, NumbersAndFlagsAreChecked) {
  std::unique_ptr<World> b = fresh();
  WorldCheckpoint nan_v = taken_;
  nan_v.v[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(refusal(*b, encode_checkpoint(nan_v)).find("v[5] = nan is not finite"), std::string::npos);
  WorldCheckpoint huge_steps = taken_;
  huge_steps.steps = std::numeric_limits<long long>::max();  // would overflow at the next step
  EXPECT_NE(refusal(*b, encode_checkpoint(huge_steps)).find("steps = "), std::string::npos);
  WorldCheckpoint inactive_grain = taken_;
  const size_t grain = static_cast<size_t>(cell_.first_grain);
  inactive_grain.active[grain] = 0;
  EXPECT_NE(refusal(*b, encode_checkpoint(inactive_grain)).find("only a fixed body may be inactive"), std::string::npos);
  WorldCheckpoint law = taken_;
  law.pairs[0].parameters.law = static_cast<NormalLaw>(7);
  EXPECT_NE(refusal(*b, encode_checkpoint(law)).find("pairs[0].parameters.law = 7"), std::string::npos);
  WorldCheckpoint gear = taken_;
  gear.integrator_state[0] = 1.0 + static_cast<double>(IntegratorKind::kGear5);  // another integrator's tag
  EXPECT_NE(refusal(*b, encode_checkpoint(gear)).find("integrator_state[0]"), std::string::npos);
  // A bool of a pair is checked as a byte, before it is read as a bool.
  std::vector<uint8_t> flag = bytes_;
  flag[layout_of(taken_).pairs + offsetof(ContactPair, active)] = 7;
  EXPECT_NE(refusal(*b, flag).find("pairs[0].active = 7 is not a bool"), std::string::npos);
}

TEST_F(CheckpointBounds, AGiantLengthFieldIsRefusedBeforeAnythingIsAllocated) {
  const Layout l = layout_of(taken_);
  const uint64_t giant = uint64_t{1} << 60;
  std::unique_ptr<World> b = fresh();
  for (const size_t at : {l.q_count, l.integrator_count, l.pairs_count, l.fixed_shapes_count, l.shape[1],
                          l.active_count, l.observers_count}) {
    std::vector<uint8_t> bytes = bytes_;
    put_u64(bytes, at, giant);
    const std::string message = refusal(*b, bytes);
    EXPECT_NE(message.find("declares " + std::to_string(giant) + " entries"), std::string::npos)
        << "length field at byte " << at << ": " << message;
  }
  std::vector<uint8_t> q = bytes_;
  put_u64(q, l.q_count, giant);
  EXPECT_NE(refusal(*b, q).find("checkpoint: q declares"), std::string::npos);
}

TEST_F(CheckpointBounds, EveryTruncationIsRefused) {
  std::unique_ptr<World> b = fresh();
  const uint64_t before = b->state_digest();
  size_t refused = 0;
  for (size_t cut = 0; cut < bytes_.size(); ++cut) {
    if (!refusal(*b, std::span<const uint8_t>(bytes_.data(), cut)).empty()) ++refused;
  }
  EXPECT_EQ(refused, bytes_.size());
  // And bytes after the end too.
  std::vector<uint8_t> longer = bytes_;
  longer.push_back(0);
  EXPECT_NE(refusal(*b, longer).find("1 bytes follow its end"), std::string::npos);
  EXPECT_EQ(b->state_digest(), before);
}

TEST_F(CheckpointBounds, FlippedBytesAreRefusedOrRunCleanly) {
  std::mt19937_64 random(20240611);
  std::uniform_int_distribution<size_t> position(0, bytes_.size() - 1);
  std::uniform_int_distribution<int> mask(1, 255);
  std::unique_ptr<World> b = fresh();
  const uint64_t pristine = b->state_digest();
  int refused = 0, restored = 0, stopped = 0, unchanged_after_refusal = 0;
  constexpr int kTrials = 3000;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<uint8_t> bytes = bytes_;
    const int flips = 1 + trial % 3;
    for (int f = 0; f < flips; ++f) bytes[position(random)] ^= static_cast<uint8_t>(mask(random));
    const std::string message = refusal(*b, bytes);
    if (!message.empty()) {
      ++refused;
      if (b->state_digest() == pristine) ++unchanged_after_refusal;
      continue;
    }
    // Restored: a flipped number that is still a number. The run goes on or its guard stops it.
    ++restored;
    try {
      for (int k = 0; k < 10; ++k) b->step();
    } catch (const SimulationError&) {
      ++stopped;
    }
    b = fresh();
  }
  EXPECT_EQ(refused + restored, kTrials);
  EXPECT_EQ(unchanged_after_refusal, refused);
  // Most bytes are numbers, most flips of a number leave one: both outcomes occur.
  EXPECT_GT(refused, kTrials / 20);
  EXPECT_GT(restored, kTrials / 20);
}

TEST(CheckpointBoundsFracture, TheFractureStateIsCheckedAgainstTheWorld) {
  testing::BuiltKerf kerf = testing::build_kerf(testing::harsh_kerf_spec());
  World& world = *kerf.world;
  const WorldCheckpoint c = world.checkpoint();
  ASSERT_EQ(c.observer_states.size(), 1u);
  const std::vector<double> good = c.observer_states[0];
  // [removed area, peak force, events, episodes, grain memories]: a fresh module's state.
  ASSERT_EQ(good.size(), 5u);
  const auto refused_with = [&](std::vector<double> state) {
    WorldCheckpoint crafted = c;
    crafted.observer_states[0] = std::move(state);
    return refusal(world, encode_checkpoint(crafted));
  };
  const double bodies = world.body_count();
  // One event, of a grain the world does not have.
  std::string message = refused_with({0.0, 0.0, 1.0, 1e-6, 0.0, 1.0, 1e-6, 1e-7, 1e-7, 1e-12, bodies, 0.0, 0.0});
  EXPECT_NE(message.find("events[0].grain = " + std::to_string(world.body_count())), std::string::npos) << message;
  // A count far beyond the values given, and one that is not a whole number.
  message = refused_with({0.0, 0.0, 1e18, 0.0, 0.0});
  EXPECT_NE(message.find("events (count) = 1e+18 is out of range; allowed a whole number in [0, 0]"), std::string::npos) << message;
  EXPECT_NE(refused_with({0.0, 0.0, 0.5, 0.0, 0.0}).find("events (count) = 0.5"), std::string::npos);
  EXPECT_NE(refused_with({0.0, 0.0, std::nan(""), 0.0, 0.0}).find("events (count) = nan"), std::string::npos);
  // A grain memory of a body that is not a grain (body 0 is a surface slot or the wire).
  std::vector<double> memory = {0.0, 0.0, 0.0, 0.0, 1.0, 0.0};
  memory.resize(5 + 13, 0.0);
  ASSERT_NE(world.spec(0).kind, BodyKind::kFree);
  EXPECT_NE(refused_with(memory).find("grain_memories[0].grain = 0 is not a grain"), std::string::npos);
  // Values after the end, and a state cut short.
  EXPECT_NE(refused_with({0.0, 0.0, 0.0, 0.0, 0.0, 1.0}).find("1 values after its end"), std::string::npos);
  EXPECT_NE(refused_with({0.0, 0.0, 0.0}).find("truncated"), std::string::npos);
  // The good state still restores.
  EXPECT_EQ(refused_with(good), "");
}

}  // namespace
}  // namespace kerf
