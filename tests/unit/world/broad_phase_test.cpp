// The cell-grid broad phase finds exactly the pairs a brute-force search finds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "world/broad_phase.h"

namespace kerf {
namespace {

std::vector<std::pair<int, int>> brute_force(const std::vector<BroadBox>& boxes,
                                             const std::vector<char>& movable,
                                             const PeriodicWindow& window) {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < static_cast<int>(boxes.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(boxes.size()); ++j) {
      if (!movable[i] && !movable[j]) continue;
      double dx = boxes[j].cx - boxes[i].cx;
      if (window.periodic()) dx = window.minimum_image(dx);
      if (std::abs(dx) <= boxes[i].hx + boxes[j].hx &&
          std::abs(boxes[j].cy - boxes[i].cy) <= boxes[i].hy + boxes[j].hy) {
        pairs.emplace_back(i, j);
      }
    }
  }
  return pairs;
}

void compare(int n, bool periodic, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double length = 100.0;
  const PeriodicWindow window = periodic ? PeriodicWindow{-20.0, length} : PeriodicWindow{};
  std::vector<BroadBox> boxes(n);
  std::vector<char> movable(n, 1);
  for (int i = 0; i < n; ++i) {
    const double size = 0.5 + 1.5 * u(rng);
    boxes[i] = {-20.0 + length * u(rng), 40.0 * u(rng), size, size * (0.5 + u(rng))};
  }
  // A few large bodies (walls), two of them fixed.
  boxes[0] = {30.0, -1.0, 70.0, 1.0};
  boxes[1] = {30.0, 41.0, 70.0, 1.0};
  movable[0] = movable[1] = 0;
  boxes[2] = {10.0, 20.0, 1.0, 25.0};
  EXPECT_EQ(find_candidate_pairs(boxes, movable, window), brute_force(boxes, movable, window))
      << "n " << n << " periodic " << periodic;
}

TEST(BroadPhase, MatchesBruteForce) {
  for (int n : {3, 10, 200, 2000}) {
    for (bool periodic : {false, true}) compare(n, periodic, 100 + n);
  }
}

TEST(BroadPhase, FindsPairsAcrossThePeriodicSeam) {
  const PeriodicWindow window{0.0, 10.0};
  const std::vector<BroadBox> boxes = {{0.2, 0.0, 0.5, 0.5}, {9.9, 0.0, 0.5, 0.5}, {5.0, 0.0, 0.5, 0.5}};
  const std::vector<char> movable(3, 1);
  const auto pairs = find_candidate_pairs(boxes, movable, window);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], std::make_pair(0, 1));
  EXPECT_TRUE(find_candidate_pairs(boxes, movable, PeriodicWindow{}).empty());
}

}  // namespace
}  // namespace kerf
