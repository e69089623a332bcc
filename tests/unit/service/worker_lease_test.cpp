// The job manager's remote workers, without a network: the test plays the kerf-worker (lease,
// run the scene here, report, upload, complete) and checks that a leased job ends as a local
// one does, bit for bit, and that cancels, stopped workers, lost workers (an expired lease),
// broken uploads and a server restart leave every job accounted for.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <iterator>
#include <thread>
#include <vector>

#include "kerf/run/scene_run.h"
#include "kerf/spec/scene_file.h"
#include "kerf/run/run_messages.h"
#include "service/job_manager.h"
#include "service/record_pruner.h"
#include "service/service_error.h"

namespace kerf::server {
namespace {

using kerf::v1::Job;
using kerf::v1::JobState;

std::string fresh_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / ("kerf-worker-lease-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

kerf::v1::SubmitRequest fluid_job(double sim_time_s, int seed = 1) {
  kerf::v1::SubmitRequest request;
  *request.mutable_scene() = load_scene_file(std::string(KERF_SCENES_DIR) + "/fluid_only.json");
  request.add_overrides("run.sim_time_s=" + std::to_string(sim_time_s));
  request.add_overrides("seed=" + std::to_string(seed));
  request.add_overrides("output.progress_interval_s=0.1");  // the server's shortest
  request.add_overrides("output.snapshot_interval_s=1e-5");
  return request;
}

JobManagerConfig remote_only(const std::string& dir, double lease_timeout_s = 30.0) {
  JobManagerConfig c;
  c.data_dir = dir + "/data";
  c.local_executors = 0;  // every job waits for a remote worker
  c.host = "server";
  c.checkpoint_interval_wall_s = 0.0;
  c.lease_timeout_s = lease_timeout_s;
  c.stop_grace_s = 0.2;  // a test's lost worker would hold a stopping server for the default's 10 s
  return c;
}

struct Fixture {
  explicit Fixture(const std::string& name, double lease_timeout_s = 30.0)
      : dir(fresh_dir(name)), store(dir + "/kerf.db"), manager(store, remote_only(dir, lease_timeout_s)) {
    manager.start();
  }
  std::string dir;
  store::Store store;
  JobManager manager;
};

template <class Call>
ErrorKind refusal(Call&& call) {
  try {
    call();
  } catch (const ServiceError& e) {
    return e.kind();
  }
  ADD_FAILURE() << "the call was not refused";
  return ErrorKind::kInternal;
}

// What a kerf-worker does with a lease: run the scene into a record of its own, reporting.
struct WorkerRun {
  RunResult result;
  std::string record;  // the record's bytes
  bool told_to_stop = false;
  bool lost = false;  // a report was refused: the lease ended (a cancel, an expiry)
};
WorkerRun run_leased(JobManager& manager, const JobManager::WorkerLease& lease, const std::string& scratch,
                     bool stop_at_first_report = false) {
  WorkerRun run;
  std::atomic<bool> stop{false};
  RunControl control;
  control.stop = &stop;
  control.record_path = scratch + "/" + lease.lease_id + ".h5";
  control.snapshot_interval_s = lease.job.snapshot_interval_s();
  control.on_progress = [&](const RunProgress& p) {
    const kerf::v1::Progress message = to_message(p);
    if (run.lost) return;
    try {
      if (manager.report(lease.lease_id, &message, nullptr) || stop_at_first_report) {
        run.told_to_stop = true;
        stop = true;
      }
    } catch (const ServiceError& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kFailedPrecondition) << e.what();
      run.lost = true;
      stop = true;
    }
  };
  run.result = run_scene(lease.job.scene(), control);
  std::ifstream in(control.record_path, std::ios::binary);
  run.record.assign(std::istreambuf_iterator<char>(in), {});
  return run;
}

kerf::v1::CompleteRequest completion(const JobManager::WorkerLease& lease, const WorkerRun& run) {
  kerf::v1::CompleteRequest request;
  request.set_lease_id(lease.lease_id);
  *request.mutable_result() = to_message(run.result);
  request.set_unstable_error(run.result.error);
  request.set_record_bytes(static_cast<std::int64_t>(run.record.size()));
  return request;
}

void upload_all(JobManager& manager, const std::string& lease_id, const std::string& record) {
  const std::size_t piece = record.size() / 3 + 1;
  for (std::size_t at = 0; at < record.size(); at += piece) {
    const std::string_view data = std::string_view(record).substr(at, piece);
    EXPECT_EQ(manager.upload(lease_id, static_cast<std::int64_t>(at), data), static_cast<std::int64_t>(at + data.size()));
  }
}

Job wait_for_state(JobManager& manager, const std::string& id, JobState::Value state, double seconds = 30.0) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    Job job = manager.get(id);
    if (job.state() == state || std::chrono::steady_clock::now() > give_up) return job;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

TEST(WorkerLease, ALeasedJobEndsAsALocalRunToTheBitsWithItsRecord) {
  Fixture f("leased");
  const Job submitted = f.manager.submit(fluid_job(3e-6));
  const auto lease = f.manager.lease("lab-pc-7/1234");
  ASSERT_TRUE(lease.has_value());
  EXPECT_EQ(lease->job.job_id(), submitted.job_id());
  EXPECT_EQ(lease->job.state(), JobState::RUNNING);
  EXPECT_EQ(lease->job.attempts(), 1);
  EXPECT_EQ(lease->job.worker(), "lab-pc-7/1234");
  EXPECT_FALSE(f.manager.lease("another").has_value());  // one job, leased once

  const WorkerRun run = run_leased(f.manager, *lease, f.dir);
  EXPECT_FALSE(run.told_to_stop);
  // The reports are the job's progress, as a local run's are.
  EXPECT_GT(f.manager.get(submitted.job_id()).progress().steps(), 0);
  ASSERT_GT(run.record.size(), 1000u);
  upload_all(f.manager, lease->lease_id, run.record);
  EXPECT_EQ(refusal([&] { f.manager.upload(lease->lease_id, static_cast<std::int64_t>(run.record.size()) + 5, "x"); }),
            ErrorKind::kInvalidArgument);  // a gap
  // A piece sent again (its answer was lost) is answered with what the server has.
  EXPECT_EQ(f.manager.upload(lease->lease_id, 0, run.record.substr(0, 1)), static_cast<std::int64_t>(run.record.size()));
  const Job done = f.manager.complete(completion(*lease, run));
  EXPECT_EQ(done.state(), JobState::SUCCEEDED) << done.error();

  // The same scene run here gives the same state, to the bit.
  const RunResult local = run_scene(lease->job.scene(), RunControl{});
  const kerf::v1::ResultResponse stored = f.manager.result(submitted.job_id());
  EXPECT_EQ(stored.result().state_digest(), local.state_digest);
  EXPECT_EQ(stored.result().removal_rate_m_per_s(), local.removal_rate_m_per_s);
  // The record is the worker's, byte for byte, where the server serves it from.
  std::ifstream kept(f.manager.artifact_path(submitted.job_id()), std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), {}), run.record);
  EXPECT_EQ(f.store.cached_result(submitted.hash())->host, "lab-pc-7/1234");
  // The lease is over.
  EXPECT_EQ(refusal([&] { f.manager.report(lease->lease_id, nullptr, nullptr); }), ErrorKind::kFailedPrecondition);
  EXPECT_EQ(refusal([&] { f.manager.complete(completion(*lease, run)); }), ErrorKind::kFailedPrecondition);
  EXPECT_EQ(refusal([&] { f.manager.report("lease-nosuchlease", nullptr, nullptr); }), ErrorKind::kFailedPrecondition);
}

TEST(WorkerLease, ACancelEndsTheJobAtOnceAndTheWorkersNextReportIsRefused) {
  Fixture f("cancel");
  const Job submitted = f.manager.submit(fluid_job(0.05));
  const auto lease = f.manager.lease("w");
  ASSERT_TRUE(lease.has_value());
  std::promise<Job> answered;
  ASSERT_FALSE(f.manager.cancel(submitted.job_id(), [&](const Job& job) { answered.set_value(job); }).has_value());
  // Answered before the worker hears of it: a lost worker would never report again.
  auto answer = answered.get_future();
  ASSERT_EQ(answer.wait_for(std::chrono::seconds(0)), std::future_status::ready);
  EXPECT_EQ(answer.get().state(), JobState::CANCELLED);
  EXPECT_EQ(f.manager.get(submitted.job_id()).state(), JobState::CANCELLED);
  const WorkerRun run = run_leased(f.manager, *lease, f.dir);
  EXPECT_TRUE(run.lost);
  EXPECT_EQ(run.result.stop_reason, "interrupted");
  EXPECT_LT(run.result.sim_time_s, 0.05);
  EXPECT_EQ(refusal([&] { f.manager.upload(lease->lease_id, 0, run.record); }), ErrorKind::kFailedPrecondition);
  EXPECT_EQ(refusal([&] { f.manager.complete(completion(*lease, run)); }), ErrorKind::kFailedPrecondition);
  EXPECT_FALSE(f.manager.lease("next").has_value());
}

TEST(WorkerLease, AStoppedWorkersJobGoesBackToTheQueueForTheNext) {
  Fixture f("stopped");
  const Job submitted = f.manager.submit(fluid_job(0.05));  // long enough to be stopped midway
  const auto first = f.manager.lease("leaving");
  ASSERT_TRUE(first.has_value());
  const WorkerRun stopped = run_leased(f.manager, *first, f.dir, /*stop_at_first_report=*/true);
  ASSERT_EQ(stopped.result.stop_reason, "interrupted");
  upload_all(f.manager, first->lease_id, stopped.record);
  EXPECT_EQ(f.manager.complete(completion(*first, stopped)).state(), JobState::QUEUED);

  const auto second = f.manager.lease("staying");
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->job.job_id(), submitted.job_id());
  EXPECT_EQ(second->job.attempts(), 2);
  EXPECT_EQ(second->job.worker(), "staying");
  // Its record, with the checkpoint the stopped run wrote, is where the next attempt goes on from.
  const std::string first_record =
      (std::filesystem::path(f.dir) / "data" / "runs" / record_file_name(submitted.job_id(), 1)).string();
  EXPECT_EQ(f.manager.resume_record(second->lease_id), first_record);
  const auto resume = f.manager.resume_point(second->job);
  ASSERT_TRUE(resume.has_value());
  EXPECT_EQ(resume->checkpoint.t, stopped.result.sim_time_s);
  EXPECT_EQ(f.manager.cancel(submitted.job_id()).state(), JobState::CANCELLED);
  EXPECT_FALSE(f.manager.lease("third").has_value());
  EXPECT_EQ(refusal([&] { f.manager.resume_record(second->lease_id); }), ErrorKind::kFailedPrecondition);

  // A job never run before has nothing to go on from.
  f.manager.submit(fluid_job(3e-6, 9));
  const auto fresh = f.manager.lease("fresh");
  ASSERT_TRUE(fresh.has_value());
  EXPECT_FALSE(f.manager.resume_point(fresh->job).has_value());
  EXPECT_EQ(refusal([&] { f.manager.resume_record(fresh->lease_id); }), ErrorKind::kNotFound);
}

TEST(WorkerLease, ALostWorkersLeaseExpiresAndItsJobIsLeasedAgain) {
  Fixture f("expired", /*lease_timeout_s=*/0.5);
  const Job submitted = f.manager.submit(fluid_job(3e-6));
  const auto lost = f.manager.lease("lost");
  ASSERT_TRUE(lost.has_value());
  EXPECT_EQ(wait_for_state(f.manager, submitted.job_id(), JobState::QUEUED).state(), JobState::QUEUED);
  EXPECT_EQ(refusal([&] { f.manager.report(lost->lease_id, nullptr, nullptr); }), ErrorKind::kFailedPrecondition);
  const auto again = f.manager.lease("found");
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->job.attempts(), 2);
  // Reports keep a lease: this one outlives the timeout twice over.
  for (int k = 0; k < 20; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_FALSE(f.manager.report(again->lease_id, nullptr, nullptr));
  }
  EXPECT_EQ(f.manager.get(submitted.job_id()).state(), JobState::RUNNING);
}

TEST(WorkerLease, AnIncompleteRecordOrAFailedRunFailsTheJobAndSaysWhy) {
  Fixture f("incomplete");
  const Job short_of_bytes = f.manager.submit(fluid_job(3e-6, 1));
  const auto lease = f.manager.lease("w");
  ASSERT_TRUE(lease.has_value());
  const WorkerRun run = run_leased(f.manager, *lease, f.dir);
  f.manager.upload(lease->lease_id, 0, std::string_view(run.record).substr(0, 100));
  const Job failed = f.manager.complete(completion(*lease, run));
  EXPECT_EQ(failed.state(), JobState::FAILED);
  EXPECT_NE(failed.error().find("incomplete: 100 of " + std::to_string(run.record.size()) + " bytes"), std::string::npos)
      << failed.error();

  const Job broken = f.manager.submit(fluid_job(3e-6, 2));
  const auto second = f.manager.lease("w");
  ASSERT_TRUE(second.has_value());
  kerf::v1::CompleteRequest request;
  request.set_lease_id(second->lease_id);
  request.set_failure("run record '/scratch/x.h5': disk full");
  const Job why = f.manager.complete(request);
  EXPECT_EQ(why.state(), JobState::FAILED);
  EXPECT_EQ(why.error(), "run record '/scratch/x.h5': disk full");
  EXPECT_NE(broken.job_id(), short_of_bytes.job_id());
}

// A long poll's answer, as the gRPC handler gets it (from whichever thread gives it).
struct Waiting {
  std::promise<std::optional<JobManager::WorkerLease>> promise;
  std::future<std::optional<JobManager::WorkerLease>> future = promise.get_future();
  JobManager::LeaseAnswer answer() {
    return [this](std::optional<JobManager::WorkerLease> lease) { promise.set_value(std::move(lease)); };
  }
  bool answered() { return future.wait_for(std::chrono::seconds(0)) == std::future_status::ready; }
};

TEST(WorkerLease, ALongPollIsAnsweredByTheFirstJobQueuedOrEmptyAtItsDeadline) {
  Fixture f("long-poll");
  // Nothing queued: the poll waits, and the submit that queues a job answers it.
  Waiting first;
  f.manager.lease_when_ready("w1", 30.0, {}, first.answer());
  EXPECT_FALSE(first.answered());
  const Job submitted = f.manager.submit(fluid_job(3e-6));
  ASSERT_TRUE(first.answered());  // before submit returned, not at the deadline
  const auto lease = first.future.get();
  ASSERT_TRUE(lease.has_value());
  EXPECT_EQ(lease->job.job_id(), submitted.job_id());
  EXPECT_EQ(f.manager.get(submitted.job_id()).worker(), "w1");

  // Work already queued: answered at once, in the call.
  f.manager.submit(fluid_job(3e-6, 2));
  Waiting second;
  f.manager.lease_when_ready("w2", 30.0, {}, second.answer());
  ASSERT_TRUE(second.answered());
  EXPECT_TRUE(second.future.get().has_value());

  // None within the wait: an empty answer at the deadline (the watch loop's tick after it).
  Waiting third;
  const auto asked = std::chrono::steady_clock::now();
  f.manager.lease_when_ready("w3", 0.3, {}, third.answer());
  ASSERT_EQ(third.future.wait_for(std::chrono::seconds(30)), std::future_status::ready);
  EXPECT_GE(std::chrono::steady_clock::now() - asked, std::chrono::milliseconds(300));
  EXPECT_FALSE(third.future.get().has_value());

  // A poll of no wait is answered at once, empty.
  Waiting fourth;
  f.manager.lease_when_ready("w4", 0.0, {}, fourth.answer());
  ASSERT_TRUE(fourth.answered());
  EXPECT_FALSE(fourth.future.get().has_value());
}

TEST(WorkerLease, AWorkerThatLeftWhileWaitingIsPassedOverAndAStopAnswersEveryPoll) {
  Fixture f("long-poll-gone");
  Waiting left, staying, last;
  std::atomic<bool> gone{false};
  f.manager.lease_when_ready("left", 30.0, [&] { return gone.load(); }, left.answer());
  f.manager.lease_when_ready("staying", 30.0, {}, staying.answer());
  f.manager.lease_when_ready("last", 30.0, {}, last.answer());
  gone = true;  // its call was cancelled: the job must not go to it
  const Job submitted = f.manager.submit(fluid_job(3e-6));
  ASSERT_TRUE(left.answered());
  EXPECT_FALSE(left.future.get().has_value());
  ASSERT_TRUE(staying.answered());
  const auto lease = staying.future.get();
  ASSERT_TRUE(lease.has_value());
  EXPECT_EQ(lease->job.job_id(), submitted.job_id());
  EXPECT_FALSE(last.answered());  // one job, one worker
  f.manager.shutdown();
  ASSERT_TRUE(last.answered());
  EXPECT_FALSE(last.future.get().has_value());
}

// ... and the next server removes the upload the first left in pieces, and nothing else.
TEST(WorkerLease, AServerStoppedWithALeaseQueuesItsJobForTheNextServer) {
  const std::string dir = fresh_dir("restart");
  std::string id;
  {
    store::Store store(dir + "/kerf.db");
    JobManager manager(store, remote_only(dir));
    manager.start();
    id = manager.submit(fluid_job(3e-6)).job_id();
    const auto lease = manager.lease("w");
    ASSERT_TRUE(lease.has_value());
    EXPECT_EQ(manager.upload(lease->lease_id, 0, "the first piece of a record"), 27);  // and no more
    manager.shutdown();
    EXPECT_FALSE(manager.lease("w").has_value());  // a stopping server leases nothing
    EXPECT_EQ(store.job(id)->state(), JobState::QUEUED);
  }
  const auto files_in_runs = [&] {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir + "/data/runs")) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  };
  const std::vector<std::string> before = files_in_runs();
  ASSERT_EQ(before.size(), 1u);
  EXPECT_EQ(std::filesystem::path(before[0]).extension(), ".part");  // the upload it never finished
  std::ofstream(dir + "/data/runs/" + record_file_name("job-other", 1)) << "a record";  // kept
  store::Store store(dir + "/kerf.db");
  JobManager next(store, remote_only(dir));
  next.start();
  EXPECT_EQ(files_in_runs(), std::vector<std::string>{record_file_name("job-other", 1)});
  const auto lease = next.lease("w");
  ASSERT_TRUE(lease.has_value());
  EXPECT_EQ(lease->job.job_id(), id);
  EXPECT_EQ(lease->job.attempts(), 2);
}

TEST(WorkerLease, AStoppingServerTakesItsWorkersCheckpointsAndTheNextServerGoesOnFromThem) {
  const std::string dir = fresh_dir("stop-grace");
  std::string id;
  double stopped_at = 0.0;
  {
    store::Store store(dir + "/kerf.db");
    JobManagerConfig config = remote_only(dir);
    config.stop_grace_s = 30.0;  // the worker below needs a report and an upload, well inside it
    JobManager manager(store, config);
    manager.start();
    id = manager.submit(fluid_job(0.05)).job_id();
    const auto lease = manager.lease("w");
    ASSERT_TRUE(lease.has_value());
    std::promise<Job> completed;
    std::thread worker([&] {
      const WorkerRun run = run_leased(manager, *lease, dir);  // told to stop by the stopping server
      EXPECT_TRUE(run.told_to_stop);
      stopped_at = run.result.sim_time_s;
      upload_all(manager, lease->lease_id, run.record);
      completed.set_value(manager.complete(completion(*lease, run)));
    });
    wait_for_state(manager, id, JobState::RUNNING);
    while (manager.get(id).progress().steps() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    manager.shutdown();  // waits for the worker's Complete
    worker.join();
    EXPECT_EQ(completed.get_future().get().state(), JobState::QUEUED);
    EXPECT_EQ(store.job(id)->state(), JobState::QUEUED);
  }
  store::Store store(dir + "/kerf.db");
  JobManager next(store, remote_only(dir));
  next.start();
  const auto lease = next.lease("w");
  ASSERT_TRUE(lease.has_value());
  EXPECT_EQ(lease->job.attempts(), 2);
  const auto resume = next.resume_point(lease->job);
  ASSERT_TRUE(resume.has_value());
  EXPECT_GT(stopped_at, 0.0);
  EXPECT_EQ(resume->checkpoint.t, stopped_at);
}

}  // namespace
}  // namespace kerf::server

namespace kerf::server {
namespace {

// The server's own executor and a remote worker take from one queue; only the remote lease
// expires. The local run reports nothing for longer than the lease timeout (its progress
// interval is 5 s), and still runs on as its first attempt.
TEST(WorkerLease, TheServersExecutorAndARemoteWorkerShareTheQueueAndOnlyTheRemoteLeaseExpires) {
  const std::string dir = fresh_dir("shared-queue");
  store::Store store(dir + "/kerf.db");
  JobManagerConfig config = remote_only(dir, /*lease_timeout_s=*/0.3);
  config.local_executors = 1;
  JobManager manager(store, config);
  manager.start();
  kerf::v1::SubmitRequest long_run = fluid_job(0.05);
  long_run.add_overrides("output.progress_interval_s=5");
  const Job local = manager.submit(long_run);
  EXPECT_EQ(wait_for_state(manager, local.job_id(), JobState::RUNNING).worker(), "server");

  const Job remote = manager.submit(fluid_job(3e-6, 2));
  const auto lease = manager.lease("remote");
  ASSERT_TRUE(lease.has_value());
  EXPECT_EQ(lease->job.job_id(), remote.job_id());  // the local executor is busy
  EXPECT_EQ(wait_for_state(manager, remote.job_id(), JobState::QUEUED).state(), JobState::QUEUED);  // expired
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // twice the timeout more
  const Job still = manager.get(local.job_id());
  EXPECT_EQ(still.state(), JobState::RUNNING);
  EXPECT_EQ(still.attempts(), 1);

  EXPECT_EQ(manager.cancel(local.job_id()).state(), JobState::CANCELLED);
  const Job done = wait_for_state(manager, remote.job_id(), JobState::SUCCEEDED);
  EXPECT_EQ(done.state(), JobState::SUCCEEDED);
  EXPECT_EQ(done.worker(), "server");  // the expired job, run here
  EXPECT_EQ(done.attempts(), 2);
}

}  // namespace
}  // namespace kerf::server
