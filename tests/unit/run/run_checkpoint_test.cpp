// A run checkpoint's framing and measures are checked before use: a crafted world size or
// measures whose counts index past their arrays give std::invalid_argument, and a good one
// restores the measures byte for byte.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "cases/shear_cell.h"
#include "run/run_checkpoint.h"

namespace kerf {
namespace {

std::string refusal(std::span<const std::uint8_t> bytes, World& world, RunMeasures& measures) {
  try {
    restore_run_checkpoint(bytes, world, measures);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RunCheckpoint, FramingAndMeasuresAreCheckedBeforeUse) {
  ShearCellSpec spec;
  spec.grains = 8;
  const ShearCell cell = make_shear_cell(spec);
  World a(cell.bodies, cell.options);
  for (int k = 0; k < 200; ++k) a.step();
  RunMeasures measures;
  for (int k = 0; k < 300; ++k) measures.rate.add(1e-9 * (k + 1), -1e-12 * k);
  const std::vector<std::uint8_t> bytes = encode_run_checkpoint(a, measures);

  World b(cell.bodies, cell.options);
  RunMeasures restored;
  ASSERT_EQ(refusal(bytes, b, restored), "");
  EXPECT_EQ(b.state_digest(), a.state_digest());
  EXPECT_EQ(std::memcmp(static_cast<const void*>(&restored), static_cast<const void*>(&measures), sizeof measures), 0);

  // A world size that would overflow the length check.
  std::vector<std::uint8_t> size = bytes;
  const std::uint64_t huge = std::numeric_limits<std::uint64_t>::max() - 7;
  std::memcpy(size.data(), &huge, sizeof huge);
  EXPECT_NE(refusal(size, b, restored).find("world_size = " + std::to_string(huge)), std::string::npos);
  // Measures of all-ones bytes: counts out of their ranges.
  std::vector<std::uint8_t> ones = bytes;
  std::memset(ones.data() + ones.size() - sizeof(RunMeasures), 0xff, sizeof(RunMeasures));
  World c(cell.bodies, cell.options);
  const std::uint64_t before = c.state_digest();
  EXPECT_NE(refusal(ones, c, restored).find("checkpoint: measures.rate: max_batches = -1"), std::string::npos);
  EXPECT_EQ(c.state_digest(), before);  // refused before the world was touched
  // Too few bytes for any run checkpoint.
  EXPECT_NE(refusal(std::span<const std::uint8_t>(bytes.data(), 4), b, restored).find("too few"), std::string::npos);
}

}  // namespace
}  // namespace kerf
