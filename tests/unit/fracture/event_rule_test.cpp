// The event rule (docs/model.md section 4) on synthetic force histories.
#include "physics/fracture/event_rule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace kerf {
namespace {

constexpr double kFcrit = 0.03;

// Every update's event, and the end-of-contact event, of one episode.
struct EpisodeEvents {
  std::vector<FractureEvent> events;
};

EpisodeEvents run_episode(FractureEventRule& rule, const std::vector<double>& forces, bool end = true) {
  EpisodeEvents r;
  for (double f : forces) {
    if (auto e = rule.update(f)) r.events.push_back(*e);
  }
  if (end) {
    if (auto e = rule.end_contact()) r.events.push_back(*e);
  }
  return r;
}

// A triangular pulse: 0 up to `peak` in `rise` steps, back to 0 in `fall` steps.
std::vector<double> pulse(double peak, int rise, int fall) {
  std::vector<double> f;
  for (int k = 0; k <= rise; ++k) f.push_back(peak * k / rise);
  for (int k = fall - 1; k >= 0; --k) f.push_back(peak * k / fall);
  return f;
}

TEST(EventRule, PeakBelowCriticalNeverFires) {
  FractureEventRule rule;
  EXPECT_TRUE(run_episode(rule, pulse(0.99 * kFcrit, 20, 20)).events.empty());
  // A peak of exactly F_crit is not above it.
  EXPECT_TRUE(run_episode(rule, pulse(kFcrit, 20, 20)).events.empty());
}

TEST(EventRule, PeakAboveCriticalFiresOnceAtTheStepAfterThePeak) {
  const double peak = 0.06;
  const int rise = 6;
  const std::vector<double> forces = pulse(peak, rise, 6);
  FractureEventRule rule;
  std::vector<int> fired_at;
  for (int k = 0; k < static_cast<int>(forces.size()); ++k) {
    if (auto e = rule.update(forces[k])) {
      fired_at.push_back(k);
      EXPECT_EQ(e->peak_force, peak);
      EXPECT_EQ(e->peak_step, rise);
      EXPECT_EQ(e->fire_step, rise + 1);
      EXPECT_EQ(e->ordinal, 1);
      EXPECT_FALSE(e->at_contact_end);
    }
  }
  EXPECT_FALSE(rule.end_contact().has_value());
  ASSERT_EQ(fired_at.size(), 1u);
  EXPECT_EQ(fired_at[0], rise + 1);
}

TEST(EventRule, PeakUpdatedMarksTheStepsThatSetTheRunningMaximum) {
  FractureEventRule rule;
  const std::vector<double> forces = {0.01, 0.02, 0.02, 0.05, 0.04, 0.045, 0.0};
  const std::vector<bool> expected = {true, true, false, true, false, false, false};
  for (size_t k = 0; k < forces.size(); ++k) {
    rule.update(forces[k]);
    EXPECT_EQ(rule.peak_updated(), expected[k]) << "step " << k;
  }
}

TEST(EventRule, SecondHigherPeakFiresAgain) {
  std::vector<double> forces = pulse(0.05, 10, 5);
  forces.pop_back();  // falls to 0.01, not 0: the contact goes on
  for (double f : pulse(0.08, 10, 10)) forces.push_back(std::max(f, 0.01));
  FractureEventRule rule;
  const EpisodeEvents r = run_episode(rule, forces);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].peak_force, 0.05);
  EXPECT_EQ(r.events[1].peak_force, 0.08);
  EXPECT_EQ(r.events[1].ordinal, 2);
  EXPECT_EQ(r.events[1].peak_step, static_cast<int64_t>(forces.size()) - 11);  // 10 falling steps after it
}

TEST(EventRule, FirstPeakRuleFiresOncePerEpisode) {
  // The history of SecondHigherPeakFiresAgain: the higher second peak does not fire.
  std::vector<double> forces = pulse(0.05, 10, 5);
  forces.pop_back();
  for (double f : pulse(0.08, 10, 10)) forces.push_back(std::max(f, 0.01));
  EventRuleParameters p;
  p.refire = EpisodeRefire::kNever;
  FractureEventRule rule(p);
  const EpisodeEvents r = run_episode(rule, forces);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].peak_force, 0.05);
  // The next episode starts fresh and fires again.
  const EpisodeEvents next = run_episode(rule, pulse(0.06, 5, 5));
  ASSERT_EQ(next.events.size(), 1u);
  EXPECT_EQ(next.events[0].peak_force, 0.06);
}

TEST(EventRule, SecondLowerPeakDoesNotFire) {
  std::vector<double> forces = {0.01, 0.08, 0.02, 0.06, 0.02, 0.079, 0.01};
  FractureEventRule rule;
  const EpisodeEvents r = run_episode(rule, forces);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].peak_force, 0.08);
  EXPECT_EQ(r.events[0].fire_step, 2);
}

// A plateau above F_crit with noise of +-nu relative: a new sample above the running maximum
// happens again and again, each followed by a dip.
std::vector<double> noisy_plateau(double level, double nu, int steps, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> noise(-nu, nu);
  std::vector<double> f;
  for (int k = 0; k <= 20; ++k) f.push_back(level * k / 20.0);
  for (int k = 0; k < steps; ++k) f.push_back(level * (1.0 + noise(rng)));
  for (int k = 19; k >= 0; --k) f.push_back(level * k / 20.0);
  return f;
}

TEST(EventRule, NoisyPlateauFiresOnceWithHysteresis) {
  std::mt19937_64 rng(7);
  const double nu = 0.002;  // noise +-0.2 %: a swing of at most 0.4 %, below h = 1 %
  const std::vector<double> forces = noisy_plateau(0.05, nu, 400, rng);
  FractureEventRule rule({kFcrit, 0.01});
  const EpisodeEvents r = run_episode(rule, forces);
  ASSERT_EQ(r.events.size(), 1u);
  // The event is the plateau's maximum, reported at its first occurrence, and fires at the
  // first later step below 99 % of it (found here from the history itself).
  size_t peak_at = 0;
  for (size_t k = 0; k < forces.size(); ++k) {
    if (forces[k] > forces[peak_at]) peak_at = k;
  }
  size_t fire_at = peak_at + 1;
  while (!(forces[fire_at] < 0.99 * forces[peak_at])) ++fire_at;
  EXPECT_EQ(r.events[0].peak_force, forces[peak_at]);
  EXPECT_EQ(r.events[0].peak_step, static_cast<int64_t>(peak_at));
  EXPECT_EQ(r.events[0].fire_step, static_cast<int64_t>(fire_at));
  EXPECT_GT(fire_at, 400u);  // on the ramp down, not on the plateau
}

TEST(EventRule, NoisyPlateauFiresRepeatedlyWithoutHysteresis) {
  // Why the hysteresis exists: with h = 0 every new maximum of the noise is a "peak".
  std::mt19937_64 rng(7);
  const std::vector<double> forces = noisy_plateau(0.05, 0.002, 400, rng);
  FractureEventRule rule({kFcrit, 0.0});
  const EpisodeEvents r = run_episode(rule, forces);
  EXPECT_GT(r.events.size(), 2u);
  for (size_t k = 1; k < r.events.size(); ++k) {
    EXPECT_GT(r.events[k].peak_force, r.events[k - 1].peak_force);  // re-armed only above the last
  }
}

TEST(EventRule, ContactEndResets) {
  FractureEventRule rule;
  // In one episode, a second peak of 0.05 after one of 0.08 does not fire ...
  std::vector<double> one = {0.0, 0.08, 0.0, 0.05, 0.0};
  EXPECT_EQ(run_episode(rule, one).events.size(), 1u);
  EXPECT_FALSE(rule.in_contact());
  EXPECT_EQ(rule.fired_peak(), 0.0);
  EXPECT_EQ(rule.running_peak(), 0.0);
  EXPECT_EQ(rule.events(), 0);
  // ... but after the contact ended, a new contact's 0.05 does, and its steps count from 0.
  const EpisodeEvents two = run_episode(rule, {0.0, 0.05, 0.0});
  ASSERT_EQ(two.events.size(), 1u);
  EXPECT_EQ(two.events[0].peak_force, 0.05);
  EXPECT_EQ(two.events[0].peak_step, 1);
  EXPECT_EQ(two.events[0].ordinal, 1);
}

TEST(EventRule, ContactEndingAtThePeakFiresThere) {
  // The contact ends before the force has fallen by h: the fall to zero is the fall.
  FractureEventRule rule;
  const EpisodeEvents r = run_episode(rule, {0.01, 0.04, 0.07, 0.0699});
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_TRUE(r.events[0].at_contact_end);
  EXPECT_EQ(r.events[0].peak_force, 0.07);
  EXPECT_EQ(r.events[0].peak_step, 2);
  EXPECT_EQ(r.events[0].fire_step, 4);
  // Below F_crit, or already fired: nothing at the end.
  EXPECT_TRUE(run_episode(rule, {0.01, 0.02}).events.empty());
  EXPECT_EQ(run_episode(rule, {0.01, 0.07, 0.01}).events.size(), 1u);
}

TEST(EventRule, ParametersFromIndentation) {
  IndentationParameters ind;
  ind.critical_force = 0.05;
  const EventRuleParameters p = event_rule_parameters_for(ind, 0.02);
  EXPECT_EQ(p.critical_force, 0.05);
  EXPECT_EQ(p.hysteresis, 0.02);
  FractureEventRule rule(p);
  EXPECT_TRUE(run_episode(rule, {0.0, 0.045, 0.0}).events.empty());
}

TEST(EventRule, BadInputIsRefused) {
  EXPECT_THROW(FractureEventRule({-0.01, 0.01}), std::invalid_argument);
  EXPECT_THROW(FractureEventRule({NAN, 0.01}), std::invalid_argument);
  EXPECT_THROW(FractureEventRule({0.03, 1.0}), std::invalid_argument);
  EXPECT_THROW(FractureEventRule({0.03, -0.1}), std::invalid_argument);
  try {
    FractureEventRule({0.03, 1.5});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hysteresis = 1.5 is out of range; allowed [0, 1)"), std::string::npos)
        << e.what();
  }
  FractureEventRule rule;
  EXPECT_THROW(rule.update(NAN), std::invalid_argument);
  EXPECT_THROW(rule.update(INFINITY), std::invalid_argument);
}

}  // namespace
}  // namespace kerf
