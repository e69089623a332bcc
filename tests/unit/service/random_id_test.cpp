// Job and lease ids: 128 random bits each, and the one form a worker accepts.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "service/random_id.h"

namespace kerf::server {
namespace {

TEST(RandomId, ThirtyTwoHexDigitsNeverTheSameTwice) {
  std::set<std::string> seen;
  int ones = 0;
  for (int k = 0; k < 1000; ++k) {
    const std::string id = random_id("job-");
    ASSERT_EQ(id.size(), 4u + 32u) << id;
    ASSERT_TRUE(is_job_id(id)) << id;
    seen.insert(id);
    for (char c : id.substr(4)) ones += __builtin_popcount(static_cast<unsigned>(c <= '9' ? c - '0' : c - 'a' + 10));
  }
  EXPECT_EQ(seen.size(), 1000u);
  // 128000 random bits: half of them ones, within 5 standard deviations (sqrt(32000) = 179).
  EXPECT_NEAR(ones, 64000, 5 * 179);
  EXPECT_EQ(random_id("lease-").rfind("lease-", 0), 0u);
}

TEST(RandomId, AJobIdIsJobAndTwelveToThirtyTwoLowercaseHexDigits) {
  EXPECT_TRUE(is_job_id("job-0123456789ab"));                  // the older, 48-bit form
  EXPECT_TRUE(is_job_id("job-0123456789abcdef0123456789abcdef"));
  EXPECT_FALSE(is_job_id("job-0123456789a"));                  // 11 digits
  EXPECT_FALSE(is_job_id("job-0123456789abcdef0123456789abcdef0"));  // 33
  EXPECT_FALSE(is_job_id("job-0123456789AB"));
  EXPECT_FALSE(is_job_id("job-../../etc/passwd"));
  EXPECT_FALSE(is_job_id("lease-0123456789ab"));
  EXPECT_FALSE(is_job_id(""));
}

}  // namespace
}  // namespace kerf::server
