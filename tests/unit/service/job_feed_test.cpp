// The feed a job's watchers follow: every state in order, only the latest progress and
// snapshot (a slow watcher skips, it never accumulates), the result last, then the end.
#include <gtest/gtest.h>

#include <memory>

#include "service/job_feed.h"

namespace kerf::server {
namespace {

using kerf::v1::JobState;
using kerf::v1::WatchEvent;

kerf::v1::Job job_in(JobState::Value state) {
  kerf::v1::Job job;
  job.set_job_id("job-1");
  job.set_state(state);
  return job;
}

kerf::v1::Progress progress_at(double t) {
  kerf::v1::Progress p;
  p.set_sim_time_s(t);
  return p;
}

TEST(JobFeed, SlowWatcherGetsTheCurrentStateThenOnlyTheLatestProgress) {
  JobFeed feed;
  feed.publish_state(job_in(JobState::QUEUED));
  feed.publish_state(job_in(JobState::RUNNING));
  for (int k = 1; k <= 1000; ++k) feed.publish_progress(progress_at(k * 1e-6));
  auto snapshot = std::make_shared<kerf::v1::Snapshot>();
  snapshot->set_t(7e-4);
  feed.publish_snapshot(snapshot);

  JobFeed::Cursor cursor;
  WatchEvent event;
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);
  EXPECT_EQ(event.job().state(), JobState::RUNNING);  // the job as it is now, not its history
  event.Clear();
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);
  EXPECT_DOUBLE_EQ(event.progress().sim_time_s(), 1e-3);  // the 1000th, not the first
  event.Clear();
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);
  EXPECT_DOUBLE_EQ(event.snapshot().t(), 7e-4);
  event.Clear();
  EXPECT_EQ(feed.next(cursor, event), JobFeed::Next::kNothing);

  feed.publish_progress(progress_at(2e-3));
  kerf::v1::RunResult result;
  result.set_steps(12345);
  feed.finish(job_in(JobState::SUCCEEDED), result);
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);
  EXPECT_DOUBLE_EQ(event.progress().sim_time_s(), 2e-3);  // the end figures before the final state
  event.Clear();
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);
  EXPECT_EQ(event.job().state(), JobState::SUCCEEDED);
  event.Clear();
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);
  EXPECT_EQ(event.result().steps(), 12345);
  event.Clear();
  EXPECT_EQ(feed.next(cursor, event), JobFeed::Next::kEnd);
}

TEST(JobFeed, NothingIsPublishedAfterTheEnd) {
  JobFeed feed;
  feed.finish(job_in(JobState::CANCELLED), std::nullopt);
  feed.publish_state(job_in(JobState::RUNNING));
  feed.publish_progress(progress_at(1.0));
  JobFeed::Cursor cursor;
  WatchEvent event;
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);
  EXPECT_EQ(event.job().state(), JobState::CANCELLED);
  EXPECT_EQ(feed.next(cursor, event), JobFeed::Next::kEnd);
}

TEST(JobFeed, KeepsABoundedNumberOfStatesAndAWatcherBehindSkipsToTheOldestKept) {
  JobFeed feed;
  JobFeed::Cursor cursor;
  WatchEvent event;
  feed.publish_state(job_in(JobState::QUEUED));
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);  // attached, then stalls
  event.Clear();
  for (int k = 1; k < 100; ++k) feed.publish_state(job_in(k % 2 ? JobState::RUNNING : JobState::QUEUED));
  int states = 0;
  while (feed.next(cursor, event) == JobFeed::Next::kEvent) {
    ASSERT_TRUE(event.has_job());
    ++states;
    event.Clear();
  }
  EXPECT_EQ(states, static_cast<int>(JobFeed::kMaxStates));
}

TEST(JobFeed, AWatcherOfAFinishedJobGetsItsStateThenItsFiguresThenItsResult) {
  JobFeed feed;
  kerf::v1::Job done = job_in(JobState::SUCCEEDED);
  done.mutable_progress()->set_steps(77);
  kerf::v1::RunResult result;
  result.set_steps(77);
  feed.finish(done, result);
  JobFeed::Cursor cursor;
  WatchEvent event;
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);
  EXPECT_EQ(event.job().state(), JobState::SUCCEEDED);
  event.Clear();
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);
  EXPECT_EQ(event.progress().steps(), 77);
  event.Clear();
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);
  EXPECT_EQ(event.result().steps(), 77);
  event.Clear();
  EXPECT_EQ(feed.next(cursor, event), JobFeed::Next::kEnd);
}

TEST(JobFeed, AWatcherThatSkipsSnapshotsGetsNone) {
  JobFeed feed;
  feed.publish_state(job_in(JobState::RUNNING));
  feed.publish_snapshot(std::make_shared<kerf::v1::Snapshot>());
  JobFeed::Cursor cursor;
  cursor.skip_snapshots = true;
  WatchEvent event;
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);
  EXPECT_TRUE(event.has_job());
  event.Clear();
  EXPECT_EQ(feed.next(cursor, event), JobFeed::Next::kNothing);
}

TEST(JobFeed, ClosingTellsWatchersToComeBack) {
  JobFeed feed;
  feed.publish_state(job_in(JobState::RUNNING));
  feed.close();
  JobFeed::Cursor cursor;
  WatchEvent event;
  ASSERT_EQ(feed.next(cursor, event), JobFeed::Next::kEvent);
  EXPECT_EQ(feed.next(cursor, event), JobFeed::Next::kClosed);
}

struct CountingSubscriber : JobFeed::Subscriber {
  int wakes = 0;
  void wake() override { ++wakes; }
};

TEST(JobFeed, PublishingWakesEverySubscriberUntilItLeaves) {
  JobFeed feed;
  auto a = std::make_shared<CountingSubscriber>();
  auto b = std::make_shared<CountingSubscriber>();
  feed.subscribe(a);
  feed.subscribe(b);
  EXPECT_EQ(a->wakes, 1);  // subscribing wakes once, to send the current state
  feed.publish_progress(progress_at(1e-6));
  feed.unsubscribe(a.get());
  feed.publish_progress(progress_at(2e-6));
  EXPECT_EQ(a->wakes, 2);
  EXPECT_EQ(b->wakes, 3);
  EXPECT_EQ(feed.subscribers(), 1u);
}

}  // namespace
}  // namespace kerf::server
