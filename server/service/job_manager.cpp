#include "service/job_manager.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <set>

#include "io/run_record.h"
#include "run/checkpoint_file.h"
#include "run/model_version.h"
#include "run/scene_run.h"
#include "spec/canonical_json.h"
#include "spec/scene_defaults.h"
#include "spec/scene_error.h"
#include "spec/scene_file.h"
#include "service/conversions.h"
#include "service/random_id.h"
#include "service/record_pruner.h"
#include "service/service_error.h"
#include "store/cache_key.h"
#include "util/format.h"

namespace kerf::server {

using kerf::v1::Job;
using kerf::v1::JobState;

namespace {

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

bool JobManager::QueueEntry::operator<(const QueueEntry& other) const {
  if (priority != other.priority) return priority < other.priority;
  return seq > other.seq;  // earlier submissions first
}

JobManager::JobManager(store::Store& store, JobManagerConfig config) : store_(store), config_(std::move(config)) {
  if (config_.workers < 0) config_.workers = 0;  // 0: remote workers (kerf-worker) only
  std::filesystem::create_directories(runs_dir());
}

JobManager::~JobManager() { shutdown(); }

void JobManager::start() {
  {
    std::lock_guard lock(mutex_);
    if (started_) return;
    started_ = true;
    for (Job& job : store_.jobs_in_states({JobState::CACHE_CHECK, JobState::QUEUED, JobState::RUNNING})) {
      if (job.state() != JobState::QUEUED) {
        job.set_state(JobState::QUEUED);
        save(job);
      }
      admit_locked(job);
    }
  }
  remove_partial_uploads();
  prune_records();  // a restart with a smaller budget; the jobs to resume are active, so kept
  std::lock_guard lock(mutex_);
  for (int w = 0; w < config_.workers; ++w) threads_.emplace_back([this] { worker_loop(); });
  threads_.emplace_back([this] { lease_watch_loop(); });
}

void JobManager::shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    for (auto& [id, active] : active_) active->stop = true;
  }
  work_ready_.notify_all();
  stopping_now_.notify_all();
  serve_lease_waiters();  // a stopping server answers every long poll with nothing
  {
    // Each remote worker hears "stop" in its next report and completes with its checkpoint.
    std::unique_lock lock(mutex_);
    lease_ended_.wait_for(lock, std::chrono::duration<double>(config_.stop_grace_s), [&] { return leases_.empty(); });
  }
  for (std::thread& t : threads_) t.join();
  threads_.clear();
  std::lock_guard lock(mutex_);
  release_leases_locked();
  for (auto& [id, active] : active_) active->feed->close();
}

void JobManager::admit_locked(const Job& job) {
  auto active = std::make_shared<Active>();
  active->job = job;
  active->feed->publish_state(job);
  in_flight_.emplace(job.hash(), job.job_id());
  active_[job.job_id()] = active;
  enqueue_locked(active);
}

void JobManager::enqueue_locked(std::shared_ptr<Active> active) {
  queue_.push_back({active->job.priority(), next_seq_++, active->job.job_id()});
  std::push_heap(queue_.begin(), queue_.end());
}

void JobManager::save(const Job& job) {
  from_store([&] { store_.update_job(job); });
}

std::optional<store::ResultRecord> JobManager::stored_result(const Job& job) {
  return from_store([&] { return store_.cached_result(job.hash()); });
}

Job JobManager::submit(const kerf::v1::SubmitRequest& request) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) throw ServiceError(ErrorKind::kUnavailable, "the server is shutting down; submit again after it restarts");
  }
  const kerf::v1::Scene scene = resolved_scene(request);
  check_limits(scene, request.snapshot_interval_s(), config_.limits);

  Job job;
  job.set_job_id(random_id("job-", 12));
  job.set_hash(store::cache_key(scene, kModelVersion));
  job.set_model_version(kModelVersion);
  job.set_priority(request.priority());
  *job.mutable_labels() = request.labels();
  job.set_snapshot_interval_s(request.snapshot_interval_s());
  job.set_submitted_unix_s(unix_now_s());
  *job.mutable_scene() = scene;
  try {
    if (!request.skip_cache()) {
      if (std::optional<store::ResultRecord> hit = store_.cached_result(job.hash())) {
        job.set_state(JobState::SUCCEEDED);
        job.set_cached(true);
        job.set_finished_unix_s(job.submitted_unix_s());
        job.mutable_progress()->set_sim_time_s(hit->result.sim_time_s());
        job.mutable_progress()->set_target_sim_time_s(scene.run().sim_time_s());
        job.mutable_progress()->set_steps(hit->result.steps());
        job.mutable_progress()->set_removal_events(hit->result.removal_events());
        job.mutable_progress()->set_removal_rate_m_per_s(hit->result.removal_rate_m_per_s());
        job.mutable_progress()->set_removal_rate_stderr_m_per_s(hit->result.removal_rate_stderr_m_per_s());
        store_.insert_job(job);
        return job;
      }
    }
    std::lock_guard lock(mutex_);
    if (stopping_) throw ServiceError(ErrorKind::kUnavailable, "the server is shutting down; submit again after it restarts");
    // Identical work in flight runs once: attach to the job that has it, and say so (the
    // answer is the only place `attached` is set). A job still waiting goes up to the highest
    // priority any of its submitters asked for; its labels stay the first submitter's.
    if (auto it = in_flight_.find(job.hash()); it != in_flight_.end()) {
      const std::shared_ptr<Active>& active = active_.at(it->second);
      if (!active->running && request.priority() > active->job.priority()) {
        active->job.set_priority(request.priority());
        save(active->job);
        enqueue_locked(active);  // its earlier entry is skipped when it comes up
      }
      Job joined = active->job;
      joined.set_attached(true);
      return joined;
    }
    // Jobs waiting, not queue entries: a job cancelled while queued, or raised, leaves an
    // entry behind until a worker pops and skips it.
    const std::size_t waiting = queued_locked();
    if (waiting >= config_.limits.max_queued) {
      throw ServiceError(ErrorKind::kQueueFull,
                         "queue: " + std::to_string(waiting) + " jobs are waiting, this server's limit is " +
                             std::to_string(config_.limits.max_queued) + " (submit again once one has started)");
    }
    job.set_state(JobState::QUEUED);
    store_.insert_job(job);
    admit_locked(job);
  } catch (const store::StoreError& e) {
    throw ServiceError(ErrorKind::kInternal, e.what());
  }
  work_ready_.notify_one();
  serve_lease_waiters();
  return job;
}

Job JobManager::finished_job(const std::string& job_id) {
  const std::optional<Job> job = from_store([&] { return store_.job(job_id); });
  if (!job) throw ServiceError(ErrorKind::kNotFound, "job '" + job_id + "' is not known to this server");
  return *job;
}

Job JobManager::get(const std::string& job_id) {
  {
    std::lock_guard lock(mutex_);
    if (auto it = active_.find(job_id); it != active_.end()) return it->second->job;
  }
  return finished_job(job_id);
}

kerf::v1::ListResponse JobManager::list(const kerf::v1::ListRequest& request) {
  kerf::v1::ListResponse page;
  try {
    page = from_store([&] { return store_.list_jobs(request, config_.limits.max_query_rows); });
  } catch (const store::QueryError& e) {
    throw ServiceError(ErrorKind::kInvalidArgument, e.what());
  }
  // The store has each state; a running job's progress is fresher in memory.
  std::lock_guard lock(mutex_);
  for (Job& job : *page.mutable_jobs()) {
    if (auto it = active_.find(job.job_id()); it != active_.end()) job = it->second->job;
  }
  return page;
}

std::optional<Job> JobManager::cancel(const std::string& job_id, CancelAnswer answer) {
  std::shared_ptr<Active> active;
  {
    std::unique_lock lock(mutex_);
    auto it = active_.find(job_id);
    if (it == active_.end()) {
      lock.unlock();
      return finished_job(job_id);  // done already: cancelling is a no-op
    }
    active = it->second;
    if (active->running) {
      // The worker stops within 256 steps, records the job as cancelled, then answers.
      active->cancel_requested = true;
      active->cancel_answers.push_back(std::move(answer));
      active->stop = true;
      if (active->lease_id.empty()) return std::nullopt;
      // A remote worker would hear of it only at its next report, which a lost worker never
      // sends: the lease ends now, and the worker's next call is refused (it drops the run).
      leases_.erase(active->lease_id);
      active->lease_id.clear();
      lease_ended_.notify_all();
    } else {
      active->job.set_state(JobState::CANCELLED);
      active->job.set_finished_unix_s(unix_now_s());
      save(active->job);
      active_.erase(job_id);
      in_flight_.erase(active->job.hash());
      // Its queue entry stays in the heap and is skipped when it comes up.
      lock.unlock();
      active->feed->finish(active->job, std::nullopt);
      return active->job;
    }
  }
  active->discard_upload();
  Outcome stopped;
  stopped.result.set_stop_reason("interrupted");
  finish_job(active, stopped);  // CANCELLED, and the answers given
  return std::nullopt;
}

Job JobManager::cancel(const std::string& job_id) {
  std::promise<Job> answered;
  std::future<Job> later = answered.get_future();
  if (std::optional<Job> now = cancel(job_id, [&answered](const Job& job) { answered.set_value(job); })) {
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
  {
    std::lock_guard lock(mutex_);
    if (auto it = active_.find(job_id); it != active_.end()) return it->second->feed;
  }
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

std::size_t JobManager::queued() const {
  std::lock_guard lock(mutex_);
  return queued_locked();
}

std::size_t JobManager::queued_locked() const {
  return std::count_if(active_.begin(), active_.end(), [](const auto& a) { return !a.second->running; });
}

std::size_t JobManager::running() const {
  std::lock_guard lock(mutex_);
  return std::count_if(active_.begin(), active_.end(), [](const auto& a) { return a.second->running; });
}

std::filesystem::path JobManager::runs_dir() const { return std::filesystem::path(config_.data_dir) / "runs"; }

std::string JobManager::record_path(const Job& job, int attempt) const {
  return (runs_dir() / record_file_name(job.job_id(), attempt)).string();
}

std::shared_ptr<JobManager::Active> JobManager::take_next_locked(const std::string& worker) {
  while (!queue_.empty()) {
    std::pop_heap(queue_.begin(), queue_.end());
    const std::string id = queue_.back().job_id;
    queue_.pop_back();
    auto it = active_.find(id);
    if (it == active_.end() || it->second->running) continue;  // cancelled while queued, or raised
    std::shared_ptr<Active> active = it->second;
    active->running = true;
    active->job.set_state(JobState::RUNNING);
    active->job.set_attempts(active->job.attempts() + 1);
    active->job.set_started_unix_s(unix_now_s());
    active->job.set_worker(worker);
    try {
      save(active->job);
    } catch (const ServiceError& e) {
      std::fprintf(stderr, "kerf-server: %s\n", e.what());
    }
    active->feed->publish_state(active->job);
    return active;
  }
  return nullptr;
}

void JobManager::worker_loop() {
  for (;;) {
    std::shared_ptr<Active> active;
    {
      std::unique_lock lock(mutex_);
      work_ready_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      active = take_next_locked(config_.host);
    }
    if (active) run_job(active);
  }
}

void JobManager::run_job(const std::shared_ptr<Active>& active) {
  Job job;
  {
    std::lock_guard lock(mutex_);
    job = active->job;
  }
  RunControl control;
  control.stop = &active->stop;
  control.record_path = record_path(job, job.attempts());
  control.checkpoint_interval_wall_s = config_.checkpoint_interval_wall_s;
  control.snapshot_interval_s = job.snapshot_interval_s();
  control.on_progress = [&](const RunProgress& p) {
    const kerf::v1::Progress message = to_message(p);
    {
      std::lock_guard lock(mutex_);
      *active->job.mutable_progress() = message;
    }
    active->feed->publish_progress(message);
  };
  control.on_snapshot = [&](const RunSnapshot& s) {
    active->feed->publish_snapshot(std::make_shared<const kerf::v1::Snapshot>(to_message(s)));
  };
  // A job run before (the server stopped or died) goes on from the latest readable checkpoint.
  double resumed_at = 0.0;
  if (std::optional<ResumePoint> resume = resume_point(job)) {
    control.resume_from = std::move(resume->checkpoint.bytes);
    control.resume_record = resume->record_path;
    resumed_at = resume->checkpoint.t;
  }
  if (!control.resume_from.empty()) {
    std::fprintf(stderr, "kerf-server: %s: attempt %d resumes from its checkpoint at t = %s s\n",
                 job.job_id().c_str(), job.attempts(), format_number(resumed_at).c_str());
  } else if (job.attempts() > 1) {
    std::fprintf(stderr, "kerf-server: %s: attempt %d starts over (no readable checkpoint)\n",
                 job.job_id().c_str(), job.attempts());
  }

  Outcome outcome;
  outcome.record_path = control.record_path;
  outcome.host = config_.host;
  try {
    const RunResult result = run_scene_or_start_over(job.scene(), control);
    outcome.result = to_message(result);
    outcome.unstable_error = result.error;
  } catch (const std::exception& e) {
    outcome.failure = e.what();
  }
  finish_job(active, outcome);
}

void JobManager::finish_job(const std::shared_ptr<Active>& active, const Outcome& outcome) {
  Job job;
  {
    std::lock_guard lock(mutex_);
    job = active->job;
  }
  const bool interrupted = outcome.failure.empty() && outcome.result.stop_reason() == "interrupted";
  // The records are tidied before the job's end is published, so that whoever sees it done
  // sees them as they stay. This job is still active, so its own records are kept. A run
  // stopped for a restart keeps its earlier attempts (a cancel can only make it end instead,
  // and leave them to the budget).
  bool stopped_for_restart = false;
  {
    std::lock_guard lock(mutex_);
    stopped_for_restart = interrupted && !active->cancel_requested;
  }
  if (!stopped_for_restart) remove_earlier_attempts(job);
  prune_records();

  std::optional<kerf::v1::RunResult> message;
  bool requeued = false;
  std::vector<CancelAnswer> cancel_answers;
  Job final_job;
  {
    std::lock_guard lock(mutex_);
    Job& done = active->job;
    std::string failure = outcome.failure;
    done.set_finished_unix_s(unix_now_s());
    if (!failure.empty()) {
      done.set_state(JobState::FAILED);
      done.set_error(failure);
    } else if (interrupted && active->cancel_requested) {
      done.set_state(JobState::CANCELLED);
    } else if (interrupted) {
      // The server or the worker is stopping: the record holds a checkpoint, the next run of
      // the job goes on from it.
      done.set_state(JobState::QUEUED);
      done.set_finished_unix_s(0.0);
      requeued = true;
    } else {
      message = outcome.result;
      store::ResultRecord record;
      record.hash = done.hash();
      record.model_version = done.model_version();
      record.job_id = done.job_id();
      record.scene = done.scene();
      record.result = *message;
      record.succeeded = outcome.result.stop_reason() != "unstable";
      record.error = outcome.unstable_error;
      record.artifact_path = outcome.record_path;
      std::error_code ignored;
      record.artifact_bytes = static_cast<std::int64_t>(std::filesystem::file_size(outcome.record_path, ignored));
      if (ignored) record.artifact_bytes = 0;
      record.host = outcome.host;
      record.started_unix_s = done.started_unix_s();
      record.finished_unix_s = done.finished_unix_s();
      try {
        store_.put_result(record);
      } catch (const store::StoreError& e) {
        failure = e.what();
      }
      if (!failure.empty()) {
        done.set_state(JobState::FAILED);
        done.set_error("the result could not be stored: " + failure);
        message.reset();
      } else if (record.succeeded) {
        done.set_state(JobState::SUCCEEDED);
      } else {
        done.set_state(JobState::FAILED);
        done.set_error(outcome.unstable_error);
        message.reset();
      }
    }
    try {
      save(done);
    } catch (const ServiceError& e) {
      std::fprintf(stderr, "kerf-server: %s\n", e.what());
    }
    active->running = false;
    if (!requeued) {
      active_.erase(done.job_id());
      in_flight_.erase(done.hash());
    } else if (!stopping_) {
      enqueue_locked(active);  // a stopped worker's job, on a server that goes on: run it again
    }
    cancel_answers.swap(active->cancel_answers);
    final_job = done;
  }
  if (requeued) {
    active->feed->publish_state(final_job);
    work_ready_.notify_one();
    serve_lease_waiters();
  } else {
    active->feed->finish(final_job, std::move(message));
  }
  for (const CancelAnswer& answer : cancel_answers) answer(final_job);
}

std::optional<JobManager::ResumePoint> JobManager::resume_point(const Job& job) const {
  const std::string scene_text = canonical_json(job.scene());
  for (int attempt = job.attempts() - 1; attempt >= 1; --attempt) {
    try {
      RecordedCheckpoint checkpoint = read_latest_checkpoint(record_path(job, attempt));
      if (checkpoint.scene == scene_text) return ResumePoint{record_path(job, attempt), std::move(checkpoint)};
    } catch (const std::exception&) {
      // No checkpoint there (the run died before its first one): try an older attempt.
    }
  }
  return std::nullopt;
}

void JobManager::remove_earlier_attempts(const Job& job) {
  for (int attempt = 1; attempt < job.attempts(); ++attempt) {
    std::error_code ignored;  // none there (a run that died before writing): nothing to do
    std::filesystem::remove(record_path(job, attempt), ignored);
  }
}

void JobManager::remove_partial_uploads() {
  // No lease outlives its server, so every upload still in pieces at start-up is one that an
  // earlier server, stopped or killed in mid-upload, will never finish: its worker sends the
  // whole record again to whichever server leases it the job next.
  std::error_code error;
  int removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(runs_dir(), error)) {
    if (entry.path().extension() != ".part") continue;
    std::error_code ignored;
    removed += std::filesystem::remove(entry.path(), ignored) ? 1 : 0;
  }
  if (removed > 0) std::fprintf(stderr, "kerf-server: removed %d unfinished record upload(s) of an earlier server\n", removed);
}

void JobManager::prune_records() {
  if (config_.max_record_bytes == 0) return;
  std::lock_guard prune(prune_mutex_);
  // Listed before the active jobs are read: a record made after the listing is not in it, and
  // one in it whose job is active now is kept.
  const std::vector<RecordFile> records = list_records(runs_dir());
  std::set<std::string> active_ids;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, active] : active_) active_ids.insert(id);
  }
  const std::vector<RecordFile> doomed = records_over_budget(
      records, config_.max_record_bytes, [&](const RecordFile& r) { return active_ids.count(record_job_id(r.path)) > 0; });
  std::size_t deleted = 0;
  std::uintmax_t freed = 0;
  for (const RecordFile& record : doomed) {
    std::error_code error;
    if (!std::filesystem::remove(record.path, error) || error) continue;
    ++deleted;
    freed += record.bytes;
    try {
      store_.forget_artifact(record.path.string());
    } catch (const store::StoreError& e) {
      std::fprintf(stderr, "kerf-server: %s\n", e.what());
    }
  }
  if (deleted > 0) {
    std::fprintf(stderr, "kerf-server: run records over --max-record-gb %s: deleted the oldest %zu (%s MB)\n",
                 format_number(static_cast<double>(config_.max_record_bytes) / 1e9).c_str(), deleted,
                 format_number(static_cast<double>(freed) / 1e6).c_str());
  }
}

}  // namespace kerf::server
