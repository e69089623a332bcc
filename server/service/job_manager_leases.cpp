// JobManager's remote workers: leases of queued jobs to kerf-worker processes (worker.proto).
// A leased job is RUNNING like one on a thread of this server; its progress and snapshots
// come in the worker's reports, its record in pieces, its end in Complete, which finishes it
// through the same finish_job as a local run.
#include <cstdio>
#include <fstream>

#include "service/job_manager.h"
#include "service/random_id.h"
#include "service/service_error.h"
#include "util/format.h"

namespace kerf::server {

using kerf::v1::Job;
using kerf::v1::JobState;
using Clock = std::chrono::steady_clock;

void JobManager::Active::discard_upload() {
  std::lock_guard upload(upload_mutex);
  upload_lease.clear();
  std::error_code ignored;
  std::filesystem::remove(upload_path, ignored);
}

std::optional<JobManager::WorkerLease> JobManager::lease(const std::string& worker) {
  std::lock_guard lock(mutex_);
  return lease_locked(worker);
}

void JobManager::lease_when_ready(const std::string& worker, double wait_s, std::function<bool()> gone,
                                  LeaseAnswer answer) {
  std::unique_lock lock(mutex_);
  std::optional<WorkerLease> now = lease_locked(worker);
  if (now || stopping_ || !(wait_s > 0.0)) {
    lock.unlock();
    answer(std::move(now));
    return;
  }
  const auto wait = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::min(wait_s, 60.0)));
  lease_waiters_.push_back({worker, Clock::now() + wait, std::move(gone), std::move(answer)});
  stopping_now_.notify_all();  // the watch loop takes the new deadline into account
}

JobManager::Answers JobManager::serve_lease_waiters_locked() {
  Answers answers;
  const auto now = Clock::now();
  for (auto it = lease_waiters_.begin(); it != lease_waiters_.end();) {
    if (stopping_ || it->deadline <= now || (it->gone && it->gone())) {
      answers.push_back([answer = std::move(it->answer)] { answer(std::nullopt); });
      it = lease_waiters_.erase(it);
      continue;
    }
    std::optional<WorkerLease> lease = lease_locked(it->worker);
    if (!lease) {
      ++it;  // no work for this one; the others are still checked for their deadlines
      continue;
    }
    answers.push_back([answer = std::move(it->answer), lease = std::move(*lease)]() mutable { answer(std::move(lease)); });
    it = lease_waiters_.erase(it);
  }
  return answers;
}

void JobManager::serve_lease_waiters() {
  Answers answers;
  {
    std::lock_guard lock(mutex_);
    if (lease_waiters_.empty()) return;
    answers = serve_lease_waiters_locked();
  }
  for (const auto& answer : answers) answer();
}

std::optional<JobManager::WorkerLease> JobManager::lease_locked(const std::string& worker) {
  if (stopping_ || !started_) return std::nullopt;
  const std::shared_ptr<Active> active = take_next_locked(worker);
  if (!active) return std::nullopt;
  active->lease_id = random_id("lease-", 16);
  active->heard = Clock::now();
  {
    // A piece of an earlier lease's upload that passed its check before that lease ended
    // waits for this, and then finds the upload is not its own.
    std::lock_guard upload(active->upload_mutex);
    active->upload_lease = active->lease_id;
    active->upload_path = record_path(active->job, active->job.attempts()) + ".part";
    active->uploaded = 0;
    std::error_code ignored;  // a piece of an earlier upload of this attempt's name
    std::filesystem::remove(active->upload_path, ignored);
  }
  leases_[active->lease_id] = active->job.job_id();
  std::fprintf(stderr, "kerf-server: %s: attempt %d leased to worker %s\n", active->job.job_id().c_str(),
               active->job.attempts(), worker.c_str());
  return WorkerLease{active->lease_id, active->job};
}

std::shared_ptr<JobManager::Active> JobManager::leased_locked(const std::string& lease_id) {
  const auto it = leases_.find(lease_id);
  if (it == leases_.end()) {
    throw ServiceError(ErrorKind::kFailedPrecondition,
                       "lease '" + lease_id + "' is not held: it was completed, its job was cancelled, or it expired (no "
                       "report for " + format_number(config_.lease_timeout_s) + " s) and its job went back to the queue");
  }
  std::shared_ptr<Active> active = active_.at(it->second);
  active->heard = Clock::now();
  return active;
}

bool JobManager::report(const std::string& lease_id, const kerf::v1::Progress* progress,
                        const kerf::v1::Snapshot* snapshot) {
  std::shared_ptr<Active> active;
  bool stop = false;
  {
    std::lock_guard lock(mutex_);
    active = leased_locked(lease_id);
    if (progress != nullptr) *active->job.mutable_progress() = *progress;
    stop = active->stop;
  }
  if (progress != nullptr) active->feed->publish_progress(*progress);
  if (snapshot != nullptr) active->feed->publish_snapshot(std::make_shared<const kerf::v1::Snapshot>(*snapshot));
  return stop;
}

std::int64_t JobManager::upload(const std::string& lease_id, std::int64_t offset, std::string_view data) {
  std::shared_ptr<Active> active;
  {
    std::lock_guard lock(mutex_);
    active = leased_locked(lease_id);
  }
  // The file is written outside the manager's lock: one lease's pieces wait for each other only.
  std::lock_guard upload(active->upload_mutex);
  if (active->upload_lease != lease_id) {
    throw ServiceError(ErrorKind::kFailedPrecondition, "lease '" + lease_id + "' ended while its piece was on its way");
  }
  if (offset != active->uploaded) {
    throw ServiceError(ErrorKind::kInvalidArgument, "offset = " + std::to_string(offset) +
                                                        " is not where the record stands: " +
                                                        std::to_string(active->uploaded) + " bytes received");
  }
  std::ofstream out(active->upload_path, std::ios::binary | std::ios::app);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) {
    throw ServiceError(ErrorKind::kInternal, "the run record '" + active->upload_path + "' could not be written");
  }
  active->uploaded += static_cast<std::int64_t>(data.size());
  return active->uploaded;
}

Job JobManager::complete(const kerf::v1::CompleteRequest& request) {
  std::shared_ptr<Active> active;
  Outcome outcome;
  std::string job_id;
  {
    std::lock_guard lock(mutex_);
    active = leased_locked(request.lease_id());
    leases_.erase(active->lease_id);
    active->lease_id.clear();
    lease_ended_.notify_all();
    outcome.host = active->job.worker();
    outcome.record_path = record_path(active->job, active->job.attempts());
    job_id = active->job.job_id();
  }
  {
    std::lock_guard upload(active->upload_mutex);
    active->upload_lease.clear();  // no piece of this lease is written after this
    if (!request.failure().empty() || !request.has_result()) {
      outcome.failure = request.failure().empty() ? "the worker completed the run without a result" : request.failure();
    } else if (request.record_bytes() != active->uploaded) {
      outcome.failure = "the run record arrived incomplete: " + std::to_string(active->uploaded) + " of " +
                        std::to_string(request.record_bytes()) + " bytes";
    } else {
      outcome.result = request.result();
      outcome.unstable_error = request.unstable_error();
    }
    std::error_code ignored;
    if (outcome.failure.empty() && active->uploaded > 0) {
      std::filesystem::rename(active->upload_path, outcome.record_path, ignored);
      if (ignored) outcome.failure = "the run record could not be kept: " + ignored.message();
    }
    std::filesystem::remove(active->upload_path, ignored);
  }
  finish_job(active, outcome);
  return get(job_id);
}

std::string JobManager::resume_record(const std::string& lease_id) {
  Job job;
  {
    std::lock_guard lock(mutex_);
    job = leased_locked(lease_id)->job;
  }
  // Read outside the lock: the earlier attempts' records of a leased job change under no one.
  const std::optional<ResumePoint> resume = resume_point(job);
  if (!resume) {
    throw ServiceError(ErrorKind::kNotFound, "job '" + job.job_id() + "' has no checkpoint of an earlier attempt");
  }
  return resume->record_path;
}

void JobManager::lease_watch_loop() {
  const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.lease_timeout_s));
  // Often enough for the long polls' deadlines and for a worker that left while it waited.
  const auto tick = std::clamp<Clock::duration>(timeout / 4, std::chrono::milliseconds(20), std::chrono::milliseconds(250));
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    stopping_now_.wait_for(lock, tick, [&] { return stopping_; });
    if (stopping_) break;
    Answers answers = serve_lease_waiters_locked();
    if (!answers.empty()) {
      lock.unlock();
      for (const auto& answer : answers) answer();
      lock.lock();
    }
    std::vector<std::shared_ptr<Active>> expired;
    for (auto it = leases_.begin(); it != leases_.end();) {
      const std::shared_ptr<Active>& active = active_.at(it->second);
      if (Clock::now() - active->heard < timeout) {
        ++it;
        continue;
      }
      std::fprintf(stderr, "kerf-server: %s: the lease of worker %s expired (no report for %s s)\n",
                   active->job.job_id().c_str(), active->job.worker().c_str(),
                   format_number(config_.lease_timeout_s).c_str());
      active->lease_id.clear();
      expired.push_back(active);
      it = leases_.erase(it);
    }
    lock.unlock();
    for (const std::shared_ptr<Active>& active : expired) {
      active->discard_upload();
      // As a run stopped midway: CANCELLED if a cancel waits for it, otherwise queued again.
      Outcome outcome;
      outcome.result.set_stop_reason("interrupted");
      finish_job(active, outcome);
    }
    lock.lock();
  }
}

void JobManager::release_leases_locked() {
  for (const auto& [lease_id, job_id] : leases_) {
    const std::shared_ptr<Active>& active = active_.at(job_id);
    active->lease_id.clear();
    active->running = false;
    active->job.set_state(JobState::QUEUED);
    try {
      save(active->job);  // the next server runs it again
    } catch (const ServiceError& e) {
      std::fprintf(stderr, "kerf-server: %s\n", e.what());
    }
  }
  leases_.clear();
}

}  // namespace kerf::server
