// The warm-up detector (measure/warmup.h): placed, landing, rebound, done, on the wire's
// contact and vertical velocity.
#include "measure/warmup.h"

#include <gtest/gtest.h>

#include <type_traits>

namespace kerf {
namespace {

TEST(Warmup, EndsAtTheTopOfTheFirstReboundAfterTheLanding) {
  WarmupDetector w;
  double t = 0.0;
  // Falling freely, not touching: placed. Still placed however fast it falls.
  for (double vy : {0.0, -0.5, -1.0, -2.0}) w.update(t += 1e-6, false, vy);
  EXPECT_EQ(w.phase(), WarmupDetector::Phase::kPlaced);
  // Touches a grain while still falling: landing, until the grains stop it.
  w.update(t += 1e-6, true, -2.0);
  w.update(t += 1e-6, true, -0.4);
  EXPECT_EQ(w.phase(), WarmupDetector::Phase::kLanding);
  w.update(t += 1e-6, true, 0.3);  // thrown back up
  EXPECT_EQ(w.phase(), WarmupDetector::Phase::kRebound);
  w.update(t += 1e-6, false, 0.1);
  EXPECT_FALSE(w.done());
  w.update(t += 1e-6, false, -0.05);  // the top of its rebound
  EXPECT_TRUE(w.done());
  EXPECT_DOUBLE_EQ(w.end_s(), t);
  w.update(t + 1e-6, true, 5.0);  // later motion changes nothing
  EXPECT_DOUBLE_EQ(w.end_s(), t);
}

TEST(Warmup, RisingBeforeTheFirstTouchIsNotALanding) {
  WarmupDetector w;
  w.update(1e-6, false, 1.0);
  w.update(2e-6, false, -1.0);
  EXPECT_EQ(w.phase(), WarmupDetector::Phase::kPlaced);
  static_assert(std::is_trivially_copyable_v<WarmupDetector>, "checkpointed as bytes");
}

}  // namespace
}  // namespace kerf
