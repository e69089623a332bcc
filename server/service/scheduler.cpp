#include "service/scheduler.h"

#include <algorithm>
#include <cstdio>

#include "kerf/util/format.h"
#include "service/unix_time.h"
#include "service/service_error.h"

namespace kerf::server {

namespace {

// A run that ended with a result that is not the scene's answer: the stability guard stopped
// it, or the server's cap on steps. Kept for the record, never a cache answer.
bool refused_run(const kerf::v1::RunResult& result) {
  return result.stop_reason() == "unstable" || result.stop_reason() == "step_limit";
}

}  // namespace

using kerf::v1::Job;
using kerf::v1::JobState;

bool Scheduler::QueueEntry::operator<(const QueueEntry& other) const {
  if (priority != other.priority) return priority < other.priority;
  return seq > other.seq;  // earlier submissions first
}

Scheduler::Scheduler(store::Store& store, RecordArchive& archive, SchedulerConfig config)
    : store_(store), archive_(archive), journal_(store), config_(config) {}

Scheduler::~Scheduler() {
  begin_stop();
  end_stop();
}

void Scheduler::settle(Later& later) {
  journal_.flush();
  for (const auto& action : later) action();
  later.clear();
}

void Scheduler::forget_old_jobs() {
  if (config_.keep_jobs_s <= 0.0) return;
  const double now = unix_now_s();
  double last = jobs_forgotten_at_.load();
  if (now - last < 60.0 || !jobs_forgotten_at_.compare_exchange_strong(last, now)) return;
  try {
    if (const int gone = store_.forget_finished_jobs(now - config_.keep_jobs_s); gone > 0) {
      std::fprintf(stderr, "kerf-server: %d jobs finished over --keep-jobs %s days ago left the job table (their "
                   "results stay)\n", gone, format_number(config_.keep_jobs_s / 86400.0).c_str());
    }
  } catch (const store::StoreError& e) {
    std::fprintf(stderr, "kerf-server: %s\n", e.what());
  }
}

void Scheduler::start() {
  {
    std::lock_guard lock(mutex_);
    if (started_ || stopping_) return;
  }
  // Before anything runs, so no lock is needed for the store: what was queued or running is
  // queued again.
  std::vector<Job> recovered;
  try {
    for (Job& job : store_.jobs_in_states({JobState::CACHE_CHECK, JobState::QUEUED, JobState::RUNNING})) {
      if (job.state() == JobState::RUNNING && job.ran_on_server()) job.set_server_deaths(job.server_deaths() + 1);
      if (job.server_deaths() >= kMostServerDeaths) {
        job.set_state(JobState::FAILED);
        job.set_finished_unix_s(unix_now_s());
        job.set_error("a server died while running it " + std::to_string(job.server_deaths()) +
                      " times: it is not run again (a job that takes its server down on resume would do so for "
                      "ever); submit it with skip_cache (kerf submit --no-cache) to start it afresh");
        std::fprintf(stderr, "kerf-server: %s: %s\n", job.job_id().c_str(), job.error().c_str());
        store_.update_job(job);
        continue;
      }
      if (job.state() != JobState::QUEUED) {
        job.set_state(JobState::QUEUED);
        store_.update_job(job);
      }
      recovered.push_back(std::move(job));
    }
  } catch (const store::StoreError& e) {
    throw ServiceError(ErrorKind::kInternal, e.what());
  }
  {
    std::lock_guard lock(mutex_);
    started_ = true;
    for (const Job& job : recovered) admit_locked(job);
  }
  forget_old_jobs();
  watch_ = std::thread([this] { lease_watch_loop(); });
}

void Scheduler::begin_stop() {
  Later later;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    for (auto& [id, active] : active_) active->stop = true;
    serve_lease_waiters_locked(later);  // a stopping server answers every long poll with nothing
  }
  stop_watch_.notify_all();
  settle(later);
  // Each executor hears "stop" (its flag, or its next report) and completes with its checkpoint.
  std::unique_lock lock(mutex_);
  lease_ended_.wait_for(lock, std::chrono::duration<double>(config_.stop_grace_s), [&] { return leases_.empty(); });
}

void Scheduler::end_stop() {
  if (watch_.joinable()) watch_.join();
  Later later;
  {
    std::lock_guard lock(mutex_);
    if (ended_) return;
    ended_ = true;
    // Remote executors that did not hand their runs back: the next server runs them again.
    for (const auto& [lease_id, job_id] : leases_) {
      const std::shared_ptr<Active>& active = active_.at(job_id);
      active->lease_id.clear();
      active->running = false;
      active->job.set_state(JobState::QUEUED);
      journal_.record(active->job);
    }
    leases_.clear();
    for (const auto& [id, active] : active_) later.push_back([feed = active->feed] { feed->close(); });
  }
  settle(later);
}

bool Scheduler::stopping() const {
  std::lock_guard lock(mutex_);
  return stopping_;
}

void Scheduler::admit_locked(const Job& job) {
  auto active = std::make_shared<Active>();
  active->job = job;
  active->feed->publish_state(job);  // nobody watches it yet
  in_flight_.emplace(job.hash(), job.job_id());
  active_[job.job_id()] = active;
  enqueue_locked(active);
}

void Scheduler::enqueue_locked(const std::shared_ptr<Active>& active) {
  queue_.push_back({active->job.priority(), next_seq_++, active->job.job_id()});
  std::push_heap(queue_.begin(), queue_.end());
}

Job Scheduler::enqueue(Job job) {
  std::shared_ptr<const JobJournal::Write> insert;
  {
    std::unique_lock lock(mutex_);
    if (stopping_) throw ServiceError(ErrorKind::kUnavailable, "the server is shutting down; submit again after it restarts");
    // Identical work in flight runs once: attach to the job that has it, and say so (the
    // answer is the only place `attached` is set). A job still waiting goes up to the highest
    // priority any of its submitters asked for; its labels stay the first submitter's.
    if (auto it = in_flight_.find(job.hash()); it != in_flight_.end()) {
      const std::shared_ptr<Active>& active = active_.at(it->second);
      if (!active->running && job.priority() > active->job.priority()) {
        active->job.set_priority(job.priority());
        journal_.record(active->job);
        enqueue_locked(active);  // its earlier entry is skipped when it comes up
      }
      Job joined = active->job;
      joined.set_attached(true);
      lock.unlock();
      journal_.flush();
      return joined;
    }
    // Jobs waiting, not queue entries: a job cancelled while queued, or raised, leaves an
    // entry behind until it comes up and is skipped.
    const std::size_t waiting = queued_locked();
    if (waiting >= config_.max_queued) {
      throw ServiceError(ErrorKind::kQueueFull,
                         "queue: " + std::to_string(waiting) + " jobs are waiting, this server's limit is " +
                             std::to_string(config_.max_queued) + " (submit again once one has started)");
    }
    job.set_state(JobState::QUEUED);
    insert = journal_.record(job, /*insert=*/true);
    admit_locked(job);
  }
  journal_.flush();
  if (!insert->error.empty()) {
    // Not kept, so not taken: the job leaves the queue unless an executor has it already (a
    // store that refuses inserts refuses its updates too, and the run's end says so).
    std::lock_guard lock(mutex_);
    if (auto it = active_.find(job.job_id()); it != active_.end() && !it->second->running) {
      active_.erase(it);
      in_flight_.erase(job.hash());
    }
    throw ServiceError(ErrorKind::kInternal, insert->error);
  }
  serve_lease_waiters();
  return job;
}

std::optional<Job> Scheduler::find(const std::string& job_id) const {
  {
    std::lock_guard lock(mutex_);
    if (auto it = active_.find(job_id); it != active_.end()) return it->second->job;
  }
  // A job leaves active_ in the same step that records its last write, so it is in one of the two.
  return journal_.pending(job_id);
}

void Scheduler::refresh(kerf::v1::ListResponse& page) const {
  for (Job& job : *page.mutable_jobs()) {
    if (std::optional<Job> fresher = find(job.job_id())) job = std::move(*fresher);
  }
}

std::shared_ptr<JobFeed> Scheduler::feed(const std::string& job_id) const {
  std::lock_guard lock(mutex_);
  const auto it = active_.find(job_id);
  return it == active_.end() ? nullptr : it->second->feed;
}

bool Scheduler::in_flight(const std::string& job_id) const {
  std::lock_guard lock(mutex_);
  return active_.count(job_id) > 0;
}

std::size_t Scheduler::queued() const {
  std::lock_guard lock(mutex_);
  return queued_locked();
}

std::size_t Scheduler::queued_locked() const {
  return std::count_if(active_.begin(), active_.end(), [](const auto& a) { return !a.second->running; });
}

std::size_t Scheduler::running() const {
  std::lock_guard lock(mutex_);
  return std::count_if(active_.begin(), active_.end(), [](const auto& a) { return a.second->running; });
}

Scheduler::CancelReply Scheduler::cancel(const std::string& job_id, CancelAnswer answer) {
  std::shared_ptr<Active> active;
  std::string lease_id;
  {
    std::unique_lock lock(mutex_);
    const auto it = active_.find(job_id);
    if (it == active_.end()) return {CancelReply::kNotInFlight, {}};
    active = it->second;
    if (!active->running) {
      active->job.set_state(JobState::CANCELLED);
      active->job.set_finished_unix_s(unix_now_s());
      journal_.record(active->job);
      active_.erase(it);
      in_flight_.erase(active->job.hash());
      // Its queue entry stays in the heap and is skipped when it comes up.
      const Job done = active->job;
      lock.unlock();
      journal_.flush();
      active->feed->finish(done, std::nullopt);
      return {CancelReply::kNow, done};
    }
    active->cancel_requested = true;
    active->cancel_answers.push_back(std::move(answer));
    active->stop = true;
    if (active->where == Executor::kInProcess) return {CancelReply::kAnswered, {}};
    // A remote executor would hear of it only at its next report, which a lost one never
    // sends: the lease ends now, and its next call is refused (it drops the run).
    lease_id = active->lease_id;
    leases_.erase(lease_id);
    active->lease_id.clear();
    lease_ended_.notify_all();
  }
  abandon_lease(active, lease_id);  // CANCELLED, and the answers given
  return {CancelReply::kAnswered, {}};
}

void Scheduler::abandon_lease(const std::shared_ptr<Active>& active, const std::string& lease_id) {
  archive_.discard_upload(lease_id);
  RunOutcome stopped;
  stopped.result.set_stop_reason("interrupted");
  finish(active, stopped);  // CANCELLED if a cancel waits for it, otherwise queued again
}

std::string Scheduler::store_result(const Job& job, const RunOutcome& outcome) {
  store::ResultRecord record;
  record.hash = job.hash();
  record.model_version = job.model_version();
  record.job_id = job.job_id();
  record.scene = job.scene();
  record.result = outcome.result;
  record.succeeded = !refused_run(outcome.result);
  record.error = outcome.unstable_error;
  record.artifact_path = outcome.record_path;
  std::error_code ignored;
  record.artifact_bytes = static_cast<std::int64_t>(std::filesystem::file_size(outcome.record_path, ignored));
  if (ignored) record.artifact_bytes = 0;
  record.host = outcome.host;
  record.started_unix_s = job.started_unix_s();
  record.finished_unix_s = job.finished_unix_s();
  try {
    store_.put_result(record);
  } catch (const store::StoreError& e) {
    return e.what();
  }
  return "";
}

Job Scheduler::finish(const std::shared_ptr<Active>& active, const RunOutcome& outcome) {
  Job job;
  bool stopped_for_restart = false;
  const bool interrupted = outcome.failure.empty() && outcome.result.stop_reason() == "interrupted";
  {
    std::lock_guard lock(mutex_);
    job = active->job;
    stopped_for_restart = interrupted && !active->cancel_requested;
  }
  // A remote result to be run again here: the job goes back to the queue for this server's own
  // executors. A run that was that check: its digest must be the worker's.
  const bool to_verify = outcome.failure.empty() && !interrupted && !outcome.verify_digest.empty();
  const bool verify_failed = outcome.failure.empty() && !interrupted && !job.verify_digest().empty() &&
                             outcome.result.state_digest() != job.verify_digest();
  job.set_finished_unix_s(unix_now_s());
  // The records are tidied, and the result stored, before the job's end is published, so
  // that whoever sees it done sees them as they stay. This job is still in flight, so its own
  // records are kept. A run stopped for a restart keeps its earlier attempts (a cancel can
  // only make it end instead, and leave them to the budget).
  if (!stopped_for_restart && !to_verify) archive_.remove_earlier_attempts(job);
  archive_.prune([this](const std::string& job_id) { return in_flight(job_id); });
  forget_old_jobs();
  const bool has_result = outcome.failure.empty() && !interrupted && !to_verify && !verify_failed;
  // The record is on disk for good before the result that names it is stored.
  std::string not_stored;
  if (has_result && std::filesystem::exists(outcome.record_path)) not_stored = archive_.make_durable(outcome.record_path);
  if (has_result && not_stored.empty()) not_stored = store_result(job, outcome);

  std::optional<kerf::v1::RunResult> result;
  bool requeued = false;
  std::vector<CancelAnswer> cancel_answers;
  Job final_job;
  {
    std::lock_guard lock(mutex_);
    Job& done = active->job;
    done.set_finished_unix_s(job.finished_unix_s());
    if (!outcome.failure.empty()) {
      done.set_state(JobState::FAILED);
      done.set_error(outcome.failure);
    } else if (interrupted && active->cancel_requested) {
      done.set_state(JobState::CANCELLED);
    } else if (interrupted) {
      // The server or the executor is stopping: the record holds a checkpoint, the next run
      // of the job goes on from it.
      done.set_state(JobState::QUEUED);
      done.set_finished_unix_s(0.0);
      requeued = true;
    } else if (to_verify) {
      done.set_state(JobState::QUEUED);
      done.set_finished_unix_s(0.0);
      done.set_verify_digest(outcome.verify_digest);
      done.set_verify_worker(job.worker());
      requeued = true;
    } else if (verify_failed) {
      done.set_state(JobState::FAILED);
      done.set_error("the worker " + job.verify_worker() + " reported the state digest " + job.verify_digest() +
                     ", and this server's own run of the job gives " + outcome.result.state_digest() +
                     ": the worker's result is dropped, and it is given no more jobs");
      barred_.insert(job.verify_worker());
    } else if (!not_stored.empty()) {
      done.set_state(JobState::FAILED);
      done.set_error("the result could not be stored: " + not_stored);
    } else if (refused_run(outcome.result)) {
      done.set_state(JobState::FAILED);
      done.set_error(outcome.unstable_error);
    } else {
      done.set_state(JobState::SUCCEEDED);
      result = outcome.result;
    }
    journal_.record(done);
    active->running = false;
    if (!requeued) {
      active_.erase(done.job_id());
      in_flight_.erase(done.hash());
    } else if (!stopping_) {
      enqueue_locked(active);  // a stopped executor's job, on a server that goes on: run it again
    }
    cancel_answers.swap(active->cancel_answers);
    final_job = done;
  }
  journal_.flush();
  if (requeued) {
    active->feed->publish_state(final_job);
    serve_lease_waiters();
  } else {
    active->feed->finish(final_job, std::move(result));
  }
  for (const CancelAnswer& answer : cancel_answers) answer(final_job);
  return final_job;
}

}  // namespace kerf::server
