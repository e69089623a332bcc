#include "service/job_manager.h"

#include <sys/random.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <future>

#include "kerf/run/model_version.h"
#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_error.h"
#include "kerf/spec/scene_file.h"
#include "service/unix_time.h"
#include "service/random_id.h"
#include "service/worker_result_check.h"
#include "service/service_error.h"
#include "store/cache_key.h"
#include "kerf/util/format.h"

namespace kerf::server {

using kerf::v1::Job;
using kerf::v1::JobState;

namespace {

// Whether this remote result is run again here: a share `fraction` of them, chosen by the
// operating system's randomness, so that a worker cannot tell which of its results are checked.
bool chosen_for_verification(double fraction) {
  if (fraction <= 0.0) return false;
  if (fraction >= 1.0) return true;
  std::uint32_t draw = 0;
  if (getrandom(&draw, sizeof draw, 0) != static_cast<ssize_t>(sizeof draw)) return true;  // in doubt, check
  return draw < fraction * 4294967296.0;
}

kerf::v1::Scene resolved_scene(const kerf::v1::SubmitRequest& request) {
  kerf::v1::Scene scene = request.scene();
  try {
    for (const std::string& assignment : request.overrides()) apply_override(scene, assignment);
    scene = resolve_defaults(std::move(scene));
    validate_scene(scene);
  } catch (const SceneError& e) {
    throw ServiceError(ErrorKind::kInvalidArgument, e.what());
  }
  const double snapshots = request.snapshot_interval_s();
  if (!std::isfinite(snapshots) || snapshots < 0.0) {
    throw ServiceError(ErrorKind::kInvalidArgument, "snapshot_interval_s = " + format_number(snapshots) +
                                                        " is out of range: 0 (no snapshots) or a positive number of seconds");
  }
  return scene;
}

// A store call on a request's path: a database failure is the server's (INTERNAL).
template <class Call>
auto from_store(Call&& call) {
  try {
    return call();
  } catch (const store::StoreError& e) {
    throw ServiceError(ErrorKind::kInternal, e.what());
  }
}

}  // namespace

namespace {

SchedulerConfig scheduler_config(const JobManagerConfig& c) {
  SchedulerConfig s;
  s.max_queued = c.limits.max_queued;
  s.lease_timeout_s = c.lease_timeout_s;
  s.stop_grace_s = c.stop_grace_s;
  s.keep_jobs_s = c.keep_jobs_s;
  return s;
}

LocalExecutorConfig executor_config(const JobManagerConfig& c) {
  return LocalExecutorConfig{c.local_executors, c.host, c.checkpoint_interval_wall_s, c.limits.max_job_steps};
}

}  // namespace

JobManager::JobManager(store::Store& store, JobManagerConfig config)
    : store_(store),
      config_(std::move(config)),
      archive_(store, std::filesystem::path(config_.data_dir) / "runs", config_.max_record_bytes),
      scheduler_(store, archive_, scheduler_config(config_)),
      executors_(scheduler_, archive_, executor_config(config_)) {}

JobManager::~JobManager() { shutdown(); }

void JobManager::start() {
  scheduler_.start();
  archive_.remove_partial_uploads();
  // A restart with a smaller budget; the jobs to resume are in flight, so kept.
  archive_.prune([this](const std::string& job_id) { return scheduler_.in_flight(job_id); });
  executors_.start();
}

void JobManager::shutdown() {
  scheduler_.begin_stop();
  executors_.join();
  scheduler_.end_stop();
}

std::optional<store::ResultRecord> JobManager::stored_result(const Job& job) {
  return from_store([&] { return store_.cached_result(job.hash()); });
}

Job JobManager::submit(const kerf::v1::SubmitRequest& request, const std::string& owner) {
  if (scheduler_.stopping()) {
    throw ServiceError(ErrorKind::kUnavailable, "the server is shutting down; submit again after it restarts");
  }
  const kerf::v1::Scene scene = resolved_scene(request);
  check_limits(scene, request.snapshot_interval_s(), config_.limits);
  check_labels(request.labels(), config_.limits);

  Job job;
  job.set_job_id(random_id("job-"));
  job.set_hash(store::cache_key(scene, kModelVersion));
  job.set_model_version(kModelVersion);
  job.set_owner(owner);
  job.set_priority(request.priority());
  *job.mutable_labels() = request.labels();
  job.set_snapshot_interval_s(request.snapshot_interval_s());
  job.set_submitted_unix_s(unix_now_s());
  *job.mutable_scene() = scene;
  if (!request.skip_cache()) {
    const std::optional<store::ResultRecord> hit = from_store([&] { return store_.cached_result(job.hash()); });
    if (hit) {
      job.set_state(JobState::SUCCEEDED);
      job.set_cached(true);
      job.set_finished_unix_s(job.submitted_unix_s());
      job.mutable_progress()->set_sim_time_s(hit->result.sim_time_s());
      job.mutable_progress()->set_target_sim_time_s(scene.run().sim_time_s());
      job.mutable_progress()->set_steps(hit->result.steps());
      job.mutable_progress()->set_removal_events(hit->result.removal_events());
      job.mutable_progress()->set_removal_rate_m_per_s(hit->result.removal_rate_m_per_s());
      job.mutable_progress()->set_removal_rate_stderr_m_per_s(hit->result.removal_rate_stderr_m_per_s());
      from_store([&] { store_.insert_job(job); });
      return job;
    }
  }
  return scheduler_.enqueue(std::move(job));
}

Job JobManager::finished_job(const std::string& job_id) {
  const std::optional<Job> job = from_store([&] { return store_.job(job_id); });
  if (!job) throw ServiceError(ErrorKind::kNotFound, "job '" + job_id + "' is not known to this server");
  return *job;
}

Job JobManager::get(const std::string& job_id) {
  if (std::optional<Job> in_flight = scheduler_.find(job_id)) return *in_flight;
  return finished_job(job_id);
}

kerf::v1::ListResponse JobManager::list(const kerf::v1::ListRequest& request) {
  kerf::v1::ListResponse page;
  try {
    page = from_store([&] { return store_.list_jobs(request, config_.limits.max_query_rows); });
  } catch (const store::QueryError& e) {
    throw ServiceError(ErrorKind::kInvalidArgument, e.what());
  }
  // The store has each state; a job in flight is fresher in memory.
  scheduler_.refresh(page);
  return page;
}

std::optional<Job> JobManager::cancel(const std::string& job_id, CancelAnswer answer) {
  const Scheduler::CancelReply reply = scheduler_.cancel(job_id, std::move(answer));
  switch (reply.kind) {
    case Scheduler::CancelReply::kNotInFlight: return finished_job(job_id);  // done already: a no-op
    case Scheduler::CancelReply::kNow: return reply.job;
    case Scheduler::CancelReply::kAnswered: break;
  }
  return std::nullopt;
}

std::optional<Job> JobManager::cancel(const std::string& job_id, const Caller& caller, CancelAnswer answer) {
  const std::string owner = get(job_id).owner();
  if (!caller.may_cancel_job_of(owner)) {
    throw ServiceError(ErrorKind::kPermissionDenied,
                       "job '" + job_id + "' was submitted by '" + owner + "'; a token cancels only its own jobs");
  }
  return cancel(job_id, std::move(answer));
}

Job JobManager::cancel(const std::string& job_id, const Caller& caller) {
  std::promise<Job> answered;
  std::future<Job> later = answered.get_future();
  if (std::optional<Job> now = cancel(job_id, caller, [&answered](const Job& job) { answered.set_value(job); })) {
    return *now;
  }
  return later.get();
}

kerf::v1::ResultResponse JobManager::result(const std::string& job_id) {
  kerf::v1::ResultResponse response;
  *response.mutable_job() = get(job_id);
  if (response.job().state() == JobState::SUCCEEDED) {
    if (std::optional<store::ResultRecord> record = stored_result(response.job())) {
      *response.mutable_result() = record->result;
    }
  }
  return response;
}

kerf::v1::QueryResultsResponse JobManager::query(const kerf::v1::QueryResultsRequest& request) {
  try {
    return from_store([&] { return store_.query(request, kModelVersion, config_.limits.max_query_rows); });
  } catch (const store::QueryError& e) {
    throw ServiceError(ErrorKind::kInvalidArgument, e.what());
  }
}

std::shared_ptr<JobFeed> JobManager::feed(const std::string& job_id) {
  if (std::shared_ptr<JobFeed> live = scheduler_.feed(job_id)) return live;
  kerf::v1::ResultResponse done = result(job_id);
  auto feed = std::make_shared<JobFeed>();
  std::optional<kerf::v1::RunResult> result;
  if (done.has_result()) result = done.result();
  feed->finish(done.job(), std::move(result));
  return feed;
}

std::string JobManager::artifact_path(const std::string& job_id) {
  const Job job = get(job_id);
  // A succeeded job's record, or that of a run the stability guard stopped: it holds the run
  // up to the stop (what a study counts of a censored run).
  if (job.state() != JobState::SUCCEEDED && job.state() != JobState::FAILED) {
    throw ServiceError(ErrorKind::kFailedPrecondition,
                       "job '" + job_id + "' is " + JobState::Value_Name(job.state()) +
                           ": a run record is served once the job has ended (succeeded, or stopped by the "
                           "stability guard)");
  }
  const std::optional<store::ResultRecord> record =
      job.state() == JobState::SUCCEEDED ? stored_result(job) : from_store([&] { return store_.stored_result(job.hash()); });
  const bool its_own = record && (job.state() == JobState::SUCCEEDED || record->job_id == job_id);
  if (!its_own || record->artifact_path.empty() || !std::filesystem::exists(record->artifact_path)) {
    throw ServiceError(ErrorKind::kNotFound, "job '" + job_id + "' has no run record on this server");
  }
  return record->artifact_path;
}

std::optional<JobManager::WorkerLease> JobManager::lease(const std::string& worker) {
  std::optional<WorkerLease> leased;
  // No wait: the answer comes before lease_when_ready returns.
  scheduler_.lease_when_ready(worker, Scheduler::Executor::kRemote, 0.0, nullptr,
                              [&leased](std::optional<WorkerLease> lease) { leased = std::move(lease); });
  return leased;
}

void JobManager::lease_when_ready(const std::string& worker, double wait_s, std::function<bool()> gone,
                                  LeaseAnswer answer) {
  scheduler_.lease_when_ready(worker, Scheduler::Executor::kRemote, wait_s, std::move(gone), std::move(answer));
}

bool JobManager::report(const std::string& lease_id, const kerf::v1::Progress* progress,
                        const kerf::v1::Snapshot* snapshot) {
  std::shared_ptr<const kerf::v1::Snapshot> shared;
  if (snapshot != nullptr) shared = std::make_shared<const kerf::v1::Snapshot>(*snapshot);
  return scheduler_.report(lease_id, progress, std::move(shared));
}

std::int64_t JobManager::upload(const std::string& lease_id, std::int64_t offset, std::string_view data) {
  scheduler_.touch(lease_id);  // a call on the lease: refused when it is not held, and it keeps it
  return archive_.append(lease_id, offset, data);
}

Job JobManager::complete(const kerf::v1::CompleteRequest& request) {
  return scheduler_.complete(request.lease_id(), [&](const Job& job) {
    RunOutcome outcome;
    outcome.host = job.worker();
    outcome.record_path = archive_.current_record_path(job);
    if (!request.failure().empty() || !request.has_result()) {
      outcome.failure = request.failure().empty() ? "the worker completed the run without a result" : request.failure();
      archive_.discard_upload(request.lease_id());
    } else if (std::string not_kept = archive_.keep_upload(request.lease_id(), request.record_bytes()); !not_kept.empty()) {
      outcome.failure = std::move(not_kept);
    } else if (std::string refused = check_worker_result(job, outcome.record_path, request.result()); !refused.empty()) {
      // Never cached, never served: the job fails saying why, and the log names the worker.
      std::fprintf(stderr, "kerf-server: %s: the result of worker %s is refused: %s\n", job.job_id().c_str(),
                   job.worker().c_str(), refused.c_str());
      outcome.failure = "the worker's result is refused: " + refused;
    } else {
      outcome.result = request.result();
      outcome.unstable_error = request.unstable_error();
      if (outcome.result.stop_reason() != "interrupted" && chosen_for_verification(config_.verify_fraction)) {
        outcome.verify_digest = outcome.result.state_digest();
      }
    }
    return outcome;
  });
}

std::string JobManager::resume_record(const std::string& lease_id) {
  const Job job = scheduler_.leased_job(lease_id);
  // Read outside any lock: the earlier attempts' records of a leased job change under no one.
  const std::optional<ResumePoint> resume = archive_.resume_point(job);
  if (!resume) {
    throw ServiceError(ErrorKind::kNotFound, "job '" + job.job_id() + "' has no checkpoint of an earlier attempt");
  }
  return resume->record_path;
}

}  // namespace kerf::server
