// Option values: ranges with open bounds, integers, numbers, states; whole text or nothing.
#include <gtest/gtest.h>

#include "option_values.h"

namespace kerf::client {
namespace {

std::string range_error(std::string_view text) {
  try {
    parse_range(text);
  } catch (const UsageError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no error for " << text;
  return {};
}

TEST(Range, BothBounds) {
  const RangeSpec r = parse_range("a=1:2");
  EXPECT_EQ(r.field, "a");
  EXPECT_EQ(r.min, 1.0);
  EXPECT_EQ(r.max, 2.0);
}

TEST(Range, OpenBounds) {
  const RangeSpec upper_only = parse_range("a=:2");
  EXPECT_FALSE(upper_only.min);
  EXPECT_EQ(upper_only.max, 2.0);
  const RangeSpec lower_only = parse_range("wire.speed_m_per_s=5:");
  EXPECT_EQ(lower_only.field, "wire.speed_m_per_s");
  EXPECT_EQ(lower_only.min, 5.0);
  EXPECT_FALSE(lower_only.max);
}

TEST(Range, NumberForms) {
  const RangeSpec r = parse_range("removal_rate_m_per_s=-1.5e-5:+2E-4");
  EXPECT_EQ(r.min, -1.5e-5);
  EXPECT_EQ(r.max, 2e-4);
  EXPECT_EQ(parse_range("a=0.1:0.1").min, 0.1);  // a point is a closed interval
}

TEST(Range, BadForms) {
  EXPECT_NE(range_error("a").find("must read FIELD=MIN:MAX"), std::string::npos);
  EXPECT_NE(range_error("=1:2").find("field before '=' is empty"), std::string::npos);
  EXPECT_NE(range_error("a=1").find("MIN:MAX"), std::string::npos);
  EXPECT_NE(range_error("a=1:2:3").find("MIN:MAX"), std::string::npos);
  EXPECT_NE(range_error("a=:").find("at least one bound"), std::string::npos);
  EXPECT_NE(range_error("a=x:2").find("lower bound is not a finite number"), std::string::npos);
  EXPECT_NE(range_error("a=1:2x").find("upper bound is not a finite number"), std::string::npos);
  EXPECT_NE(range_error("a=1:inf").find("upper bound"), std::string::npos);
  EXPECT_NE(range_error("a=nan:").find("lower bound"), std::string::npos);
  EXPECT_NE(range_error("a=3:2").find("lower bound is above the upper bound"), std::string::npos);
  EXPECT_NE(range_error("a= 1:2").find("lower bound"), std::string::npos);
  // The message quotes what was refused.
  EXPECT_EQ(range_error("a=3:2"), "--range 'a=3:2': the lower bound is above the upper bound");
}

TEST(KeyValue, SplitsAtTheFirstEquals) {
  EXPECT_EQ(parse_key_value("--label", "a=b=c"), (std::pair<std::string, std::string>{"a", "b=c"}));
  EXPECT_EQ(parse_key_value("--label", "a="), (std::pair<std::string, std::string>{"a", ""}));
  EXPECT_THROW(parse_key_value("--label", "a"), UsageError);
  EXPECT_THROW(parse_key_value("--label", "=b"), UsageError);
}

TEST(Integer, WholeTextInRange) {
  EXPECT_EQ(parse_integer("--limit", "42", 0, 100), 42);
  EXPECT_EQ(parse_integer("--priority", "-7", -10, 10), -7);
  EXPECT_EQ(parse_integer("--priority", "+7", -10, 10), 7);
  EXPECT_THROW(parse_integer("--limit", "", 0, 100), UsageError);
  EXPECT_THROW(parse_integer("--limit", "4.5", 0, 100), UsageError);
  EXPECT_THROW(parse_integer("--limit", "12abc", 0, 100), UsageError);
  EXPECT_THROW(parse_integer("--limit", "101", 0, 100), UsageError);
  EXPECT_THROW(parse_integer("--limit", "99999999999999999999999", 0, 100), UsageError);
}

TEST(FiniteDouble, RefusesJunkAndInfinities) {
  EXPECT_EQ(parse_finite_double("--snapshots", "1e-7"), 1e-7);
  EXPECT_EQ(parse_finite_double("--snapshots", "0"), 0.0);
  EXPECT_THROW(parse_finite_double("--snapshots", "inf"), UsageError);
  EXPECT_THROW(parse_finite_double("--snapshots", "1s"), UsageError);
  EXPECT_THROW(parse_finite_double("--snapshots", ""), UsageError);
}

TEST(JobState, EitherCase) {
  EXPECT_EQ(parse_job_state("succeeded"), kerf::v1::JobState::SUCCEEDED);
  EXPECT_EQ(parse_job_state("CACHE_CHECK"), kerf::v1::JobState::CACHE_CHECK);
  EXPECT_EQ(parse_job_state("Cancelled"), kerf::v1::JobState::CANCELLED);
  EXPECT_THROW(parse_job_state("unknown"), UsageError);
  EXPECT_THROW(parse_job_state("4"), UsageError);
  EXPECT_THROW(parse_job_state(""), UsageError);
}

}  // namespace
}  // namespace kerf::client
