// The world's tally of how the pairs of its contact list were settled (World::pair_outcomes).
#include <gtest/gtest.h>

#include "cases/shear_cell.h"
#include "world/world.h"

namespace kerf {
namespace {

long long total(const PairOutcomes& o) {
  return o.boxes_apart + o.remembered_apart + o.found_apart + o.overlapping;
}

// Every pair of the list is counted once a step, and the contacts counted are the contacts the
// world reports. In the dense shear cell nearly every pair that is apart with its boxes
// overlapping is settled by its remembered face: the kernel's cold path is for pairs met for
// the first time. (Were the world to lose its pairs' memories, at a rebuild of the list say,
// the cold share would be 1.)
TEST(PairOutcomes, EachPairCountedOnceAStepAndApartPairsSettledByWhatTheyRemember) {
  ShearCellSpec spec;
  spec.grains = 40;
  const ShearCell cell = make_shear_cell(spec);
  World world(cell.bodies, cell.options);
  const PairOutcomes before = world.pair_outcomes();  // the evaluation before the first step
  long long pairs_walked = 0, contacts_reported = 0;
  for (int k = 0; k < 3000; ++k) {
    world.step();
    pairs_walked += static_cast<long long>(world.pair_list_stats().pairs);  // the list this step walked
    contacts_reported += static_cast<long long>(world.contacts().size());
  }
  const PairOutcomes after = world.pair_outcomes();
  EXPECT_EQ(total(after) - total(before), pairs_walked);
  EXPECT_EQ(after.overlapping - before.overlapping, contacts_reported);
  ASSERT_GT(world.pair_list_stats().rebuilds, 1);  // memories have had to survive rebuilds

  const long long remembered = after.remembered_apart - before.remembered_apart;
  const long long cold = after.found_apart - before.found_apart;
  EXPECT_GT(remembered, pairs_walked / 10);  // a real share of the work (here 58 %), not a corner
  EXPECT_LT(static_cast<double>(cold), 0.01 * static_cast<double>(remembered + cold))
      << cold << " cold, " << remembered << " remembered";
  EXPECT_LT(after.cold_share_of_apart(), 0.01);
}

}  // namespace
}  // namespace kerf
