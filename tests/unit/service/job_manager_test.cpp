// The job manager without a network: what a submit becomes, the cache, deduplication,
// cancellation, limits, and a restart that goes on from the checkpoint to the same state.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <future>
#include <limits>
#include <thread>

#include "kerf/io/run_record.h"
#include "kerf/run/model_version.h"
#include "kerf/run/scene_run.h"
#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_file.h"
#include "service/job_manager.h"
#include "service/record_pruner.h"
#include "service/service_error.h"
#include "store/cache_key.h"

namespace kerf::server {
namespace {

using kerf::v1::Job;
using kerf::v1::JobState;

std::string fresh_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / ("kerf-job-manager-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

kerf::v1::SubmitRequest fluid_job(double sim_time_s) {
  kerf::v1::SubmitRequest request;
  *request.mutable_scene() = load_scene_file(std::string(KERF_SCENES_DIR) + "/fluid_only.json");
  request.add_overrides("run.sim_time_s=" + std::to_string(sim_time_s));
  request.add_overrides("output.progress_interval_s=0.1");  // progress soon after the start
  return request;
}

Job wait_until(JobManager& manager, const std::string& id, bool (*done)(const Job&), double seconds = 120.0) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    Job job = manager.get(id);
    if (done(job) || std::chrono::steady_clock::now() > give_up) return job;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool finished(const Job& job) {
  return job.state() == JobState::SUCCEEDED || job.state() == JobState::FAILED || job.state() == JobState::CANCELLED;
}
bool running_with_progress(const Job& job) { return job.state() == JobState::RUNNING && job.progress().steps() > 0; }

struct Fixture {
  explicit Fixture(const std::string& name, int workers = 1)
      : dir(fresh_dir(name)), store(dir + "/kerf.db"), manager(store, config(dir, workers)) {
    manager.start();
  }
  static JobManagerConfig config(const std::string& dir, int workers) {
    JobManagerConfig c;
    c.data_dir = dir + "/data";
    c.local_executors = workers;
    c.host = "test";
    c.checkpoint_interval_wall_s = 0.0;
    return c;
  }
  std::string dir;
  store::Store store;
  JobManager manager;
};

// A run the stability guard stops fails, is never a cache answer, and keeps its record: what
// a study counts of a censored run, up to the stop.
TEST(JobManager, AGuardStoppedJobFailsAndKeepsItsRecord) {
  Fixture f("guard");
  kerf::v1::SubmitRequest request = fluid_job(2e-6);
  request.add_overrides("numerics.time_step_s=3e-8");  // a fifth of a collision a step
  const Job first = f.manager.submit(request);
  const Job done = wait_until(f.manager, first.job_id(), finished);
  ASSERT_EQ(done.state(), JobState::FAILED);
  EXPECT_NE(done.error().find("unstable"), std::string::npos) << done.error();
  const std::string record = f.manager.artifact_path(first.job_id());
  ASSERT_TRUE(std::filesystem::exists(record));
  const RecordedHistory history = read_recorded_history(record, 1.0);
  ASSERT_FALSE(history.samples.empty());
  EXPECT_LT(history.samples.back().t, 2e-6);  // it ends at the stop
  const Job again = f.manager.submit(request);
  EXPECT_FALSE(again.cached());  // a failed run is never the answer
  wait_until(f.manager, again.job_id(), finished);
  // Each failed job serves its own record.
  EXPECT_NE(f.manager.artifact_path(again.job_id()), "");
}

// The server's cap on a job's steps ends a run that would go on, fails its job with why, and
// keeps its record; it is never a cache answer.
TEST(JobManager, AJobThatReachesTheServersStepCapFailsSayingSo) {
  const std::string dir = fresh_dir("step-cap");
  store::Store store(dir + "/kerf.db");
  JobManagerConfig config = Fixture::config(dir, 1);
  config.limits.max_job_steps = 1000;
  JobManager manager(store, config);
  manager.start();
  const Job first = manager.submit(fluid_job(1e-3));  // far more than 1000 steps
  const Job done = wait_until(manager, first.job_id(), finished);
  ASSERT_EQ(done.state(), JobState::FAILED);
  EXPECT_NE(done.error().find("stopped after 1024 steps"), std::string::npos) << done.error();  // checked every 256
  EXPECT_NE(done.error().find("this server's limit of steps a job"), std::string::npos) << done.error();
  EXPECT_EQ(done.progress().steps(), 1024);
  EXPECT_TRUE(std::filesystem::exists(manager.artifact_path(first.job_id())));
  EXPECT_FALSE(manager.submit(fluid_job(1e-3)).cached());
}

TEST(JobManager, RunsAJobThenAnswersTheSamePhysicsFromTheCache) {
  Fixture f("cache");
  kerf::v1::SubmitRequest request = fluid_job(2e-6);
  const Job first = f.manager.submit(request);
  EXPECT_FALSE(first.cached());
  EXPECT_EQ(first.state(), JobState::QUEUED);
  EXPECT_EQ(first.hash(), store::cache_key(first.scene(), kModelVersion));
  const Job done = wait_until(f.manager, first.job_id(), finished);
  ASSERT_EQ(done.state(), JobState::SUCCEEDED) << done.error();
  EXPECT_EQ(done.attempts(), 1);
  const kerf::v1::ResultResponse result = f.manager.result(first.job_id());
  EXPECT_GT(result.result().steps(), 0);
  EXPECT_NEAR(result.result().sim_time_s(), 2e-6, 1e-7);
  EXPECT_TRUE(std::filesystem::exists(f.manager.artifact_path(first.job_id())));

  // Labels, priority and the snapshot cadence are not physics: still a hit.
  request.set_priority(5);
  (*request.mutable_labels())["study"] = "speed";
  request.set_snapshot_interval_s(1e-7);
  const Job again = f.manager.submit(request);
  EXPECT_TRUE(again.cached());
  EXPECT_EQ(again.state(), JobState::SUCCEEDED);
  EXPECT_EQ(again.hash(), first.hash());
  EXPECT_NE(again.job_id(), first.job_id());
  EXPECT_EQ(f.manager.result(again.job_id()).result().state_digest(), result.result().state_digest());
}

TEST(JobManager, SkipCacheRunsAgainToTheSameBits) {
  Fixture f("determinism");
  kerf::v1::SubmitRequest request = fluid_job(2e-6);
  request.set_skip_cache(true);
  const Job a = wait_until(f.manager, f.manager.submit(request).job_id(), finished);
  const Job b = wait_until(f.manager, f.manager.submit(request).job_id(), finished);
  ASSERT_EQ(a.state(), JobState::SUCCEEDED);
  ASSERT_EQ(b.state(), JobState::SUCCEEDED);
  EXPECT_NE(a.job_id(), b.job_id());
  const kerf::v1::RunResult ra = f.manager.result(a.job_id()).result();
  const kerf::v1::RunResult rb = f.manager.result(b.job_id()).result();
  EXPECT_EQ(ra.state_digest(), rb.state_digest());
  EXPECT_EQ(ra.steps(), rb.steps());
  EXPECT_EQ(ra.removal_rate_m_per_s(), rb.removal_rate_m_per_s());
}

// Cancels the job that keeps the one worker busy, then waits for `a` and `b`, which must succeed.
std::pair<Job, Job> both_run_once_freed(JobManager& manager, const Job& blocker, const Job& a, const Job& b) {
  manager.cancel(blocker.job_id());
  std::pair<Job, Job> done{wait_until(manager, a.job_id(), finished), wait_until(manager, b.job_id(), finished)};
  EXPECT_EQ(done.first.state(), JobState::SUCCEEDED) << done.first.error();
  EXPECT_EQ(done.second.state(), JobState::SUCCEEDED) << done.second.error();
  return done;
}

TEST(JobManager, IdenticalWorkInFlightRunsOnceAndPriorityOrdersTheQueue) {
  Fixture f("dedup");
  const Job blocker = f.manager.submit(fluid_job(4e-5));  // keeps the one worker busy
  wait_until(f.manager, blocker.job_id(), running_with_progress);
  const Job low = f.manager.submit(fluid_job(2e-6));
  const Job same = f.manager.submit(fluid_job(2e-6));
  EXPECT_EQ(same.job_id(), low.job_id());  // attached, not queued twice
  EXPECT_FALSE(low.attached());
  EXPECT_TRUE(same.attached());             // and told so
  EXPECT_FALSE(f.manager.get(low.job_id()).attached());  // the job itself is unchanged
  kerf::v1::SubmitRequest urgent = fluid_job(3e-6);
  urgent.set_priority(10);
  const Job high = f.manager.submit(urgent);
  EXPECT_EQ(f.manager.queued(), 2u);
  const auto [high_done, low_done] = both_run_once_freed(f.manager, blocker, high, low);
  EXPECT_LE(high_done.started_unix_s(), low_done.started_unix_s());
}

TEST(JobManager, CancelsQueuedAndRunningJobs) {
  Fixture f("cancel");
  const Job running = f.manager.submit(fluid_job(1e-3));
  wait_until(f.manager, running.job_id(), running_with_progress);
  const Job queued = f.manager.submit(fluid_job(3e-6));
  EXPECT_EQ(f.manager.cancel(queued.job_id()).state(), JobState::CANCELLED);
  const Job stopped = f.manager.cancel(running.job_id());
  EXPECT_EQ(stopped.state(), JobState::CANCELLED);
  EXPECT_LT(stopped.progress().sim_time_s(), 1e-3);
  EXPECT_EQ(f.manager.cancel(running.job_id()).state(), JobState::CANCELLED);  // again: a no-op
  EXPECT_EQ(f.manager.running(), 0u);
  // A cancelled run is no result: the same physics runs when asked again.
  EXPECT_FALSE(f.manager.submit(fluid_job(3e-6)).cached());
}

// Cancel's caller is a gRPC thread: for a running job it must not wait for the engine to stop.
// The worker answers, from its own thread, with the job as recorded.
TEST(JobManager, ARunningJobsCancelIsAnsweredByItsWorkerNotByTheCaller) {
  Fixture f("cancel-answer");
  const Job running = f.manager.submit(fluid_job(1e-3));
  wait_until(f.manager, running.job_id(), running_with_progress);
  std::promise<std::pair<Job, std::thread::id>> answered;
  std::future<std::pair<Job, std::thread::id>> answer = answered.get_future();
  const std::optional<Job> now = f.manager.cancel(running.job_id(), [&answered](const Job& job) {
    answered.set_value({job, std::this_thread::get_id()});
  });
  EXPECT_FALSE(now.has_value());
  const auto [job, thread] = answer.get();
  EXPECT_EQ(job.state(), JobState::CANCELLED);
  EXPECT_NE(thread, std::this_thread::get_id());
  EXPECT_EQ(f.manager.get(running.job_id()).state(), JobState::CANCELLED);  // recorded before the answer
  // A finished job is answered at once, and the callback is not kept.
  const std::optional<Job> again = f.manager.cancel(running.job_id(), [](const Job&) { ADD_FAILURE(); });
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->state(), JobState::CANCELLED);
}

void expect_refused(JobManager& manager, const kerf::v1::SubmitRequest& request, ErrorKind kind,
                    const std::string& says) {
  try {
    manager.submit(request);
    ADD_FAILURE() << "accepted; expected a refusal saying '" << says << "'";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
}

TEST(JobManager, RefusesBadScenesAndWorkOverTheLimitsNamingTheField) {
  Fixture f("limits");
  kerf::v1::SubmitRequest bad = fluid_job(2e-6);
  bad.add_overrides("wire.speed_m_per_s=-3");
  expect_refused(f.manager, bad, ErrorKind::kInvalidArgument, "wire.speed_m_per_s = -3");
  kerf::v1::SubmitRequest unknown = fluid_job(2e-6);
  unknown.add_overrides("wire.sped=3");
  expect_refused(f.manager, unknown, ErrorKind::kInvalidArgument, "wire.sped");
  kerf::v1::SubmitRequest many = fluid_job(2e-6);
  many.add_overrides("grains.count=3000");
  many.add_overrides("window.length_um=5000");
  expect_refused(f.manager, many, ErrorKind::kOverLimit, "grains.count = 3000");
  expect_refused(f.manager, fluid_job(0.5), ErrorKind::kOverLimit, "run.sim_time_s = 0.5");
  kerf::v1::SubmitRequest chatty = fluid_job(1e-3);
  chatty.set_snapshot_interval_s(1e-9);
  expect_refused(f.manager, chatty, ErrorKind::kOverLimit, "snapshot_interval_s = 1e-09");
  kerf::v1::SubmitRequest negative = fluid_job(1e-6);
  negative.set_snapshot_interval_s(-1.0);
  expect_refused(f.manager, negative, ErrorKind::kInvalidArgument, "snapshot_interval_s = -1");
  try {
    f.manager.get("job-nonexistent");
    ADD_FAILURE() << "an unknown job was found";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
  }
}

// Labels are free-form but bounded: their count and each key's and value's bytes, refused
// with the limit, and a long key is echoed only in part.
TEST(JobManager, RefusesLabelsOverTheLimitsEchoingOnlyTheStartOfWhatWasSent) {
  Fixture f("labels");
  kerf::v1::SubmitRequest many = fluid_job(2e-6);
  const std::string value = "v";
  for (int k = 0; k < 33; ++k) (*many.mutable_labels())[std::to_string(k)] = value;
  expect_refused(f.manager, many, ErrorKind::kOverLimit, "labels: 33 of them is over this server's limit: at most 32");
  kerf::v1::SubmitRequest long_key = fluid_job(2e-6);
  (*long_key.mutable_labels())[std::string(100000, 'k')] = "v";
  try {
    f.manager.submit(long_key);
    ADD_FAILURE() << "a 100 kB key was taken";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kOverLimit);
    EXPECT_NE(std::string(e.what()).find("... (100000 bytes)' is over this server's limit: at most 64 bytes"),
              std::string::npos)
        << e.what();
    EXPECT_LT(std::string(e.what()).size(), 200u);
  }
  kerf::v1::SubmitRequest long_value = fluid_job(2e-6);
  (*long_value.mutable_labels())["study"] = std::string(257, 'v');
  expect_refused(f.manager, long_value, ErrorKind::kOverLimit, "at most 256 bytes, it has 257");
  kerf::v1::SubmitRequest empty_key = fluid_job(2e-6);
  (*empty_key.mutable_labels())[""] = "v";
  expect_refused(f.manager, empty_key, ErrorKind::kInvalidArgument, "a label's key is empty");
  const std::string long_error(5000, 'x');
  const std::string cut = bounded_message(long_error);
  EXPECT_EQ(cut.size(), kMostErrorBytes + 23);  // "... (5000 bytes in all)"
  EXPECT_EQ(cut.substr(kMostErrorBytes), "... (5000 bytes in all)");
  EXPECT_EQ(bounded_message("short"), "short");
}

TEST(JobManager, RefusesSubmitsOverTheQueueLimit) {
  const std::string dir = fresh_dir("queue");
  store::Store store(dir + "/kerf.db");
  JobManagerConfig config = Fixture::config(dir, 1);
  config.limits.max_queued = 2;
  JobManager manager(store, config);
  manager.start();
  const Job blocker = manager.submit(fluid_job(1e-3));
  wait_until(manager, blocker.job_id(), running_with_progress);
  const Job waiting = manager.submit(fluid_job(2e-6));
  manager.submit(fluid_job(3e-6));
  expect_refused(manager, fluid_job(4e-6), ErrorKind::kQueueFull, "limit is 2");
  // A job cancelled while it waited frees its place at once (its entry lingers in the heap).
  EXPECT_EQ(manager.cancel(waiting.job_id()).state(), JobState::CANCELLED);
  EXPECT_EQ(manager.submit(fluid_job(4e-6)).state(), JobState::QUEUED);
  expect_refused(manager, fluid_job(5e-6), ErrorKind::kQueueFull, "limit is 2");
  manager.shutdown();
}

TEST(JobManager, ASubmitThatAttachesRaisesTheWaitingJobsPriorityNeverLowersIt) {
  Fixture f("raise");
  const Job blocker = f.manager.submit(fluid_job(4e-5));  // keeps the one worker busy
  wait_until(f.manager, blocker.job_id(), running_with_progress);
  const Job first = f.manager.submit(fluid_job(2e-6));  // priority 0
  kerf::v1::SubmitRequest other = fluid_job(3e-6);
  other.set_priority(5);
  const Job second = f.manager.submit(other);
  kerf::v1::SubmitRequest urgent = fluid_job(2e-6);
  urgent.set_priority(10);
  (*urgent.mutable_labels())["by"] = "urgent";
  const Job joined = f.manager.submit(urgent);
  EXPECT_TRUE(joined.attached());
  EXPECT_EQ(joined.job_id(), first.job_id());
  EXPECT_EQ(joined.priority(), 10);
  EXPECT_TRUE(joined.labels().empty());  // the first submitter's
  kerf::v1::SubmitRequest lazy = fluid_job(2e-6);
  lazy.set_priority(1);
  EXPECT_EQ(f.manager.submit(lazy).priority(), 10);
  EXPECT_EQ(f.store.job(first.job_id())->priority(), 10);  // kept for a restart's queue
  EXPECT_EQ(f.manager.queued(), 2u);
  const auto [first_done, second_done] = both_run_once_freed(f.manager, blocker, first, second);
  EXPECT_LT(first_done.started_unix_s(), second_done.started_unix_s());  // 10 before 5
  EXPECT_EQ(first_done.attempts(), 1);  // run once, its earlier queue entry skipped
}

// A job found RUNNING at start-up is one its server died with: the first time it is queued
// again; the second time it fails, so that a job that kills its server on resume cannot do so
// for ever.
TEST(JobManager, AJobWhoseServerDiedWithItTwiceFailsInsteadOfRunningAgain) {
  const std::string dir = fresh_dir("server-deaths");
  auto running = [](const std::string& id, int deaths, bool here = true) {
    Job job;
    job.set_job_id(id);
    job.set_hash("hash-" + id);
    job.set_state(JobState::RUNNING);
    job.set_attempts(deaths + 1);
    job.set_server_deaths(deaths);
    job.set_ran_on_server(here);
    return job;
  };
  store::Store store(dir + "/kerf.db");
  store.insert_job(running("job-00000000000a", 0));
  store.insert_job(running("job-00000000000b", 1));
  // On a remote worker when its server died: that run cannot have caused it, and does not count.
  store.insert_job(running("job-00000000000c", 1, false));
  JobManager manager(store, Fixture::config(dir, 0));  // no executor: nothing runs
  manager.start();
  const Job once = manager.get("job-00000000000a");
  EXPECT_EQ(once.state(), JobState::QUEUED);
  EXPECT_EQ(once.server_deaths(), 1);
  const Job twice = manager.get("job-00000000000b");
  EXPECT_EQ(twice.state(), JobState::FAILED);
  EXPECT_EQ(twice.server_deaths(), 2);
  EXPECT_NE(twice.error().find("a server died while running it 2 times"), std::string::npos) << twice.error();
  EXPECT_EQ(store.job("job-00000000000b")->state(), JobState::FAILED);  // in the store, not only in memory
  const Job remote = manager.get("job-00000000000c");
  EXPECT_EQ(remote.state(), JobState::QUEUED);
  EXPECT_EQ(remote.server_deaths(), 1);
  EXPECT_EQ(manager.queued(), 2u);
}

TEST(JobManager, ARestartRunsQueuedJobsAndResumesRunningOnesToTheSameState) {
  const std::string dir = fresh_dir("restart");
  kerf::v1::SubmitRequest long_job = fluid_job(1.5e-4);
  std::string running_id, queued_id;
  {
    store::Store store(dir + "/kerf.db");
    JobManager manager(store, Fixture::config(dir, 1));
    manager.start();
    running_id = manager.submit(long_job).job_id();
    const Job midway = wait_until(manager, running_id, running_with_progress);
    ASSERT_EQ(midway.state(), JobState::RUNNING);
    queued_id = manager.submit(fluid_job(2e-6)).job_id();
    manager.shutdown();
    const Job parked = manager.get(running_id);
    EXPECT_EQ(parked.state(), JobState::QUEUED);
    EXPECT_EQ(parked.attempts(), 1);
    EXPECT_GT(parked.progress().sim_time_s(), 0.0);
    EXPECT_LT(parked.progress().sim_time_s(), 1.5e-4);
  }
  store::Store store(dir + "/kerf.db");
  JobManager manager(store, Fixture::config(dir, 1));
  manager.start();
  const Job resumed = wait_until(manager, running_id, finished);
  const Job other = wait_until(manager, queued_id, finished);
  ASSERT_EQ(resumed.state(), JobState::SUCCEEDED) << resumed.error();
  ASSERT_EQ(other.state(), JobState::SUCCEEDED) << other.error();
  EXPECT_EQ(resumed.attempts(), 2);

  // The resumed job ends in the state of a run that was never interrupted.
  kerf::v1::Scene scene = long_job.scene();
  for (const std::string& o : long_job.overrides()) apply_override(scene, o);
  RunControl straight_control;
  straight_control.record_path = dir + "/straight.h5";
  const RunResult straight = run_scene(resolve_defaults(scene), straight_control);
  const kerf::v1::RunResult answer = manager.result(running_id).result();
  EXPECT_EQ(answer.state_digest(), straight.state_digest);
  EXPECT_EQ(answer.steps(), straight.steps);
  // Its record is the whole run's: the first attempt's samples, then the second's, as one.
  const double all = std::numeric_limits<double>::infinity();
  const RecordedHistory expected = read_recorded_history(straight_control.record_path, all);
  const RecordedHistory got = read_recorded_history(manager.artifact_path(running_id), all);
  ASSERT_EQ(got.samples.size(), expected.samples.size());
  for (std::size_t i = 0; i < got.samples.size(); ++i) {
    EXPECT_EQ(got.samples[i].t, expected.samples[i].t) << i;
    EXPECT_EQ(got.samples[i].steps, expected.samples[i].steps) << i;
  }
  EXPECT_EQ(got.snapshots.size(), expected.snapshots.size());
  // The first attempt's record went once the second, which carries it, was done.
  EXPECT_FALSE(std::filesystem::exists(dir + "/data/runs/" + running_id + "-1.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/data/runs/" + running_id + "-2.h5"));
}

// True if `f` throws a ServiceError of `kind`.
template <class F>
bool throws_kind(F&& f, ErrorKind kind) {
  try {
    f();
  } catch (const ServiceError& e) {
    return e.kind() == kind;
  }
  return false;
}

TEST(JobManager, RunRecordsOverTheBudgetAreDeletedOldestFirstAndTheResultsStay) {
  const std::string dir = fresh_dir("budget");
  // One record's size, from the same run outside the server (the seed does not change it).
  kerf::v1::Scene scene = fluid_job(2e-6).scene();
  apply_override(scene, "run.sim_time_s=2e-6");
  RunControl probe;
  probe.record_path = dir + "/probe.h5";
  run_scene(resolve_defaults(scene), probe);
  const std::uintmax_t one = std::filesystem::file_size(probe.record_path);
  ASSERT_GT(one, 1000u);

  JobManagerConfig config = Fixture::config(dir, 1);
  config.max_record_bytes = one * 3 / 2;  // room for one record, not two
  std::vector<std::string> ids;
  {
    store::Store store(dir + "/kerf.db");
    JobManager manager(store, config);
    manager.start();
    for (int seed : {71, 72, 73}) {
      kerf::v1::SubmitRequest request = fluid_job(2e-6);
      request.add_overrides("seed=" + std::to_string(seed));
      ids.push_back(manager.submit(request).job_id());
      ASSERT_EQ(wait_until(manager, ids.back(), finished).state(), JobState::SUCCEEDED);
      // After each job, only the newest record is left.
      EXPECT_TRUE(std::filesystem::exists(manager.artifact_path(ids.back())));
      EXPECT_LE(std::filesystem::file_size(manager.artifact_path(ids.back())), config.max_record_bytes);
    }
    for (std::size_t k = 0; k + 1 < ids.size(); ++k) {
      EXPECT_TRUE(throws_kind([&] { manager.artifact_path(ids[k]); }, ErrorKind::kNotFound)) << k;
      EXPECT_GT(manager.result(ids[k]).result().steps(), 0) << k;  // the numbers stay
    }
    // The database says which results still have a record.
    const kerf::v1::QueryResultsResponse rows = manager.query({});
    ASSERT_EQ(rows.rows_size(), 3);
    int with_record = 0;
    for (const kerf::v1::ResultRow& row : rows.rows()) with_record += row.artifact_bytes() > 0 ? 1 : 0;
    EXPECT_EQ(with_record, 1);
    EXPECT_EQ(rows.rows(0).job_id(), ids.back());  // the newest, which kept its record
    EXPECT_GT(rows.rows(0).artifact_bytes(), 0);
  }
  // A restart with a smaller budget prunes before it runs anything.
  config.max_record_bytes = one / 2;
  store::Store store(dir + "/kerf.db");
  JobManager manager(store, config);
  manager.start();
  EXPECT_TRUE(throws_kind([&] { manager.artifact_path(ids.back()); }, ErrorKind::kNotFound));
  EXPECT_TRUE(list_records(dir + "/data/runs").empty());
}

TEST(RecordPruner, DeletesTheOldestNotInUseUntilTheRestFit) {
  const auto at = [](int seconds) { return std::filesystem::file_time_type(std::chrono::seconds(seconds)); };
  const std::vector<RecordFile> records = {{"runs/job-a-1.h5", 40, at(1)}, {"runs/job-b-1.h5", 30, at(2)},
                                           {"runs/job-c-2.h5", 20, at(3)}, {"runs/job-d-1.h5", 10, at(4)}};
  const auto none = [](const RecordFile&) { return false; };
  const auto names = [](const std::vector<RecordFile>& files) {
    std::vector<std::string> out;
    for (const RecordFile& f : files) out.push_back(f.path.filename().string());
    return out;
  };
  EXPECT_TRUE(records_over_budget(records, 0, none).empty());    // no budget, no limit
  EXPECT_TRUE(records_over_budget(records, 100, none).empty());  // 100 fit in 100
  EXPECT_EQ(names(records_over_budget(records, 99, none)), (std::vector<std::string>{"job-a-1.h5"}));
  EXPECT_EQ(names(records_over_budget(records, 30, none)), (std::vector<std::string>{"job-a-1.h5", "job-b-1.h5"}));
  EXPECT_EQ(names(records_over_budget(records, 1, none)).size(), 4u);
  // A record in use is passed over; the next oldest goes instead.
  const auto a_runs = [](const RecordFile& f) { return record_job_id(f.path) == "job-a"; };
  EXPECT_EQ(names(records_over_budget(records, 70, a_runs)), (std::vector<std::string>{"job-b-1.h5"}));
  EXPECT_EQ(names(records_over_budget(records, 60, a_runs)), (std::vector<std::string>{"job-b-1.h5", "job-c-2.h5"}));
  EXPECT_EQ(names(records_over_budget(records, 1, a_runs)).size(), 3u);  // over budget still, by job-a's
  EXPECT_EQ(record_job_id("runs/job-1a2b-3.h5"), "job-1a2b");
  EXPECT_EQ(record_job_id("job-x-12.h5"), "job-x");
  EXPECT_EQ(record_file_name("job-1a2b", 3), "job-1a2b-3.h5");  // what record_job_id reads back
  EXPECT_EQ(record_job_id(record_file_name("job-x-y", 12)), "job-x-y");
}

TEST(RecordPruner, ListsRecordsOldestFirstAndNothingElse) {
  const std::string dir = fresh_dir("list-records");
  for (const char* name : {"job-b-1.h5", "job-a-1.h5", "notes.txt"}) {
    std::FILE* f = std::fopen((dir + "/" + name).c_str(), "w");
    std::fputs("0123456789", f);
    std::fclose(f);
  }
  std::filesystem::last_write_time(dir + "/job-b-1.h5", std::filesystem::file_time_type(std::chrono::seconds(100)));
  std::filesystem::last_write_time(dir + "/job-a-1.h5", std::filesystem::file_time_type(std::chrono::seconds(200)));
  const std::vector<RecordFile> records = list_records(dir);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].path.filename(), "job-b-1.h5");  // older, though later by name
  EXPECT_EQ(records[1].path.filename(), "job-a-1.h5");
  EXPECT_EQ(records[0].bytes, 10u);
  EXPECT_TRUE(list_records(dir + "/missing").empty());
}

TEST(RecordPruner, AnUploadOnItsWayCountsInTheBudgetAndIsNeverDeleted) {
  const std::string dir = fresh_dir("list-parts");
  for (const char* name : {"job-old-1.h5", "job-up-1.h5.part", "job-up-1.part"}) {
    std::FILE* f = std::fopen((dir + "/" + name).c_str(), "w");
    std::fputs("0123456789", f);
    std::fclose(f);
  }
  std::filesystem::last_write_time(dir + "/job-up-1.h5.part", std::filesystem::file_time_type(std::chrono::seconds(100)));
  std::filesystem::last_write_time(dir + "/job-old-1.h5", std::filesystem::file_time_type(std::chrono::seconds(200)));
  const std::vector<RecordFile> records = list_records(dir);
  ASSERT_EQ(records.size(), 2u);  // not "job-up-1.part": no upload's name
  EXPECT_EQ(records[0].path.filename(), "job-up-1.h5.part");
  EXPECT_EQ(record_job_id(records[0].path), "job-up");
  // 20 bytes over a budget of 15: the finished record goes, the upload (its job in flight) stays.
  const std::vector<RecordFile> doomed =
      records_over_budget(records, 15, [](const RecordFile& r) { return record_job_id(r.path) == "job-up"; });
  ASSERT_EQ(doomed.size(), 1u);
  EXPECT_EQ(doomed[0].path.filename(), "job-old-1.h5");
}

}  // namespace
}  // namespace kerf::server
