// The journal of job-table writes: in the order recorded, visible until written, and a failed
// insert told to whoever made it.
#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "service/job_journal.h"

namespace kerf::server {
namespace {

using kerf::v1::Job;
using kerf::v1::JobState;

std::string fresh_db(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / ("kerf-journal-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return (dir / "kerf.db").string();
}

Job job(const std::string& id, JobState::Value state, int attempts = 0) {
  Job j;
  j.set_job_id(id);
  j.set_hash("hash-" + id);
  j.set_state(state);
  j.set_attempts(attempts);
  return j;
}

TEST(JobJournal, AJobReadsAsItsNewestWriteUntilTheStoreHasIt) {
  store::Store store(fresh_db("pending"));
  JobJournal journal(store);
  journal.record(job("job-a", JobState::QUEUED), /*insert=*/true);
  journal.record(job("job-a", JobState::RUNNING, 1));
  journal.record(job("job-a", JobState::SUCCEEDED, 1));
  ASSERT_TRUE(journal.pending("job-a").has_value());
  EXPECT_EQ(journal.pending("job-a")->state(), JobState::SUCCEEDED);
  EXPECT_FALSE(store.job("job-a").has_value());  // nothing written before the flush
  EXPECT_FALSE(journal.pending("job-b").has_value());

  journal.flush();
  EXPECT_FALSE(journal.pending("job-a").has_value());
  ASSERT_TRUE(store.job("job-a").has_value());
  EXPECT_EQ(store.job("job-a")->state(), JobState::SUCCEEDED);  // the last, not the first
  EXPECT_EQ(store.job("job-a")->attempts(), 1);
}

TEST(JobJournal, AnInsertTheStoreRefusesSaysWhyAndLeavesNothingPending) {
  store::Store store(fresh_db("refused"));
  JobJournal journal(store);
  const auto first = journal.record(job("job-a", JobState::QUEUED), true);
  const auto again = journal.record(job("job-a", JobState::QUEUED), true);  // the same id
  journal.flush();
  EXPECT_TRUE(first->error.empty()) << first->error;
  EXPECT_FALSE(again->error.empty());
  EXPECT_FALSE(journal.pending("job-a").has_value());
  EXPECT_EQ(store.job("job-a")->state(), JobState::QUEUED);
}

// Threads that change one job under one lock, as the scheduler's callers do, and flush after
// letting it go, in whatever order they get there: the store ends with the last change.
TEST(JobJournal, WritesFlushedByManyThreadsLandInTheOrderTheyWereRecorded) {
  store::Store store(fresh_db("order"));
  JobJournal journal(store);
  journal.record(job("job-a", JobState::QUEUED), true);
  journal.flush();
  std::mutex scheduler_lock;
  int attempts = 0;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int k = 0; k < 50; ++k) {
        {
          std::lock_guard lock(scheduler_lock);
          journal.record(job("job-a", JobState::RUNNING, ++attempts));
        }
        journal.flush();
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(store.job("job-a")->attempts(), 200);
  EXPECT_FALSE(journal.pending("job-a").has_value());
}

}  // namespace
}  // namespace kerf::server
