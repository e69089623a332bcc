// The step on several threads: every chunk of a range exactly once, a chunk's exception
// passed on, and a world that steps to the same bits on 1, 2 and 3 threads.
#include "world/step_threads.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "cases/dense_squares.h"
#include "cases/shear_cell.h"

namespace kerf {
namespace {

TEST(StepThreadsTest, EveryIndexExactlyOnce) {
  for (int threads : {1, 2, 3}) {
    StepThreads pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (size_t count : {0, 1, 63, 64, 65, 1000}) {
      for (size_t chunk : {1, 7, 64}) {
        std::vector<int> seen(count, 0);
        for (int round = 0; round < 3; ++round) {
          pool.for_chunks(count, chunk, [&](size_t begin, size_t end) {
            for (size_t k = begin; k < end; ++k) ++seen[k];
          });
        }
        for (size_t k = 0; k < count; ++k) ASSERT_EQ(seen[k], 3) << threads << " " << count << " " << chunk << " " << k;
      }
    }
  }
}

TEST(StepThreadsTest, TheFirstChunksExceptionIsRethrown) {
  StepThreads pool(2);
  try {
    pool.for_chunks(100, 10, [](size_t begin, size_t) {
      if (begin >= 30) throw std::runtime_error("chunk " + std::to_string(begin / 10));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "chunk 3");
  }
  // The pool goes on working after a throw.
  std::vector<int> seen(50, 0);
  pool.for_chunks(50, 10, [&](size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) ++seen[k];
  });
  for (int s : seen) EXPECT_EQ(s, 1);
}

TEST(StepThreadsTest, ZeroMeansEveryCore) {
  EXPECT_GE(resolve_thread_count(0), 1);
  EXPECT_EQ(resolve_thread_count(3), 3);
}

// The world `make` builds, stepped `steps` times on 1, 2 and 3 threads: the same digest.
template <class Make>
void expect_same_bits_on_threads(Make make, int steps) {
  std::vector<uint64_t> digests;
  for (int threads : {1, 2, 3}) {
    auto [bodies, options] = make();
    options.threads = threads;
    World world(bodies, options);
    for (int k = 0; k < steps; ++k) world.step();
    digests.push_back(world.state_digest());
  }
  EXPECT_EQ(digests[1], digests[0]) << "2 threads";
  EXPECT_EQ(digests[2], digests[0]) << "3 threads";
}

// 400 grains sheared under load: contacts opening, closing and sliding, the seam, rotations.
TEST(StepThreadsTest, ShearCellIsTheSameToTheBitOnOneTwoAndThreeThreads) {
  expect_same_bits_on_threads(
      [] {
        ShearCellSpec spec;
        spec.grains = 400;
        ShearCell cell = make_shear_cell(spec);
        return std::pair{cell.bodies, cell.options};
      },
      600);
}

TEST(StepThreadsTest, DenseStackIsTheSameToTheBitOnOneTwoAndThreeThreads) {
  expect_same_bits_on_threads(
      [] {
        DenseSquaresSpec spec;
        spec.squares = 400;
        DenseSquares stack = make_dense_squares(spec);
        return std::pair{stack.bodies, stack.options};
      },
      300);
}

TEST(StepThreadsTest, NegativeThreadCountIsRefusedByName) {
  ShearCellSpec spec;
  ShearCell cell = make_shear_cell(spec);
  cell.options.threads = -1;
  try {
    World world(cell.bodies, cell.options);
    FAIL() << "accepted threads = -1";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("threads = -1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kerf
