// The scheduler's leases: how a queued job goes to an executor, in this process or remote, how
// the executor's calls keep it, and how a remote lease not heard from expires.
#include <algorithm>
#include <cstdio>

#include "service/unix_time.h"
#include "service/random_id.h"
#include "service/record_bound.h"
#include "service/scheduler.h"
#include "service/service_error.h"
#include "kerf/util/format.h"

namespace kerf::server {

using kerf::v1::Job;
using kerf::v1::JobState;
using Clock = std::chrono::steady_clock;

std::optional<Scheduler::Lease> Scheduler::lease_locked(const std::string& executor, Executor where, Later& later) {
  if (stopping_ || !started_) return std::nullopt;
  if (where == Executor::kRemote && barred_.count(executor) != 0) return std::nullopt;
  // Jobs a remote executor may not take (a check the server runs itself) wait aside, and go
  // back into the queue as they were.
  std::vector<QueueEntry> kept_for_here;
  const auto put_back = [&] {
    for (QueueEntry& entry : kept_for_here) {
      queue_.push_back(std::move(entry));
      std::push_heap(queue_.begin(), queue_.end());
    }
    kept_for_here.clear();
  };
  while (!queue_.empty()) {
    std::pop_heap(queue_.begin(), queue_.end());
    QueueEntry entry = std::move(queue_.back());
    queue_.pop_back();
    const std::string id = entry.job_id;
    const auto it = active_.find(id);
    if (it == active_.end() || it->second->running) continue;  // cancelled while queued, or raised
    if (where == Executor::kRemote && !it->second->job.verify_digest().empty()) {
      kept_for_here.push_back(std::move(entry));
      continue;
    }
    put_back();
    const std::shared_ptr<Active> active = it->second;
    active->running = true;
    active->job.set_state(JobState::RUNNING);
    active->job.set_attempts(active->job.attempts() + 1);
    active->job.set_started_unix_s(unix_now_s());
    active->job.set_worker(executor);
    active->job.set_ran_on_server(where == Executor::kInProcess);
    journal_.record(active->job);
    later.push_back([feed = active->feed, job = active->job] { feed->publish_state(job); });
    active->lease_id = random_id("lease-");
    active->where = where;
    active->heard = Clock::now();
    leases_[active->lease_id] = id;
    if (where == Executor::kRemote) {
      archive_.begin_upload(active->lease_id, archive_.current_record_path(active->job),
                            most_record_bytes(active->job.scene()));
      std::fprintf(stderr, "kerf-server: %s: attempt %d leased to worker %s\n", id.c_str(), active->job.attempts(),
                   executor.c_str());
    }
    // The stop flag lives as long as whoever holds the lease needs it.
    return Lease{active->lease_id, active->job, std::shared_ptr<const std::atomic<bool>>(active, &active->stop)};
  }
  put_back();
  return std::nullopt;
}

bool Scheduler::barred(const std::string& executor) const {
  std::lock_guard lock(mutex_);
  return barred_.count(executor) != 0;
}

void Scheduler::lease_when_ready(const std::string& executor, Executor where, double wait_s,
                                 std::function<bool()> gone, LeaseAnswer answer) {
  Later later;
  std::optional<Lease> now;
  {
    std::lock_guard lock(mutex_);
    now = lease_locked(executor, where, later);
    if (!now && !stopping_ && wait_s > 0.0) {
      const auto wait = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::min(wait_s, 60.0)));
      lease_waiters_.push_back({executor, where, Clock::now() + wait, std::move(gone), std::move(answer)});
      answer = nullptr;  // the waiter's now
    }
  }
  settle(later);
  if (answer) answer(std::move(now));
}

void Scheduler::serve_lease_waiters_locked(Later& later) {
  const auto now = Clock::now();
  for (auto it = lease_waiters_.begin(); it != lease_waiters_.end();) {
    if (stopping_ || it->deadline <= now || (it->gone && it->gone())) {
      later.push_back([answer = std::move(it->answer)] { answer(std::nullopt); });
      it = lease_waiters_.erase(it);
      continue;
    }
    std::optional<Lease> lease = lease_locked(it->executor, it->where, later);
    if (!lease) {
      ++it;  // no work for this one; the others are still checked for their deadlines
      continue;
    }
    later.push_back([answer = std::move(it->answer), lease = std::move(*lease)]() mutable { answer(std::move(lease)); });
    it = lease_waiters_.erase(it);
  }
}

void Scheduler::serve_lease_waiters() {
  Later later;
  {
    std::lock_guard lock(mutex_);
    if (lease_waiters_.empty()) return;
    serve_lease_waiters_locked(later);
  }
  settle(later);
}

std::shared_ptr<Scheduler::Active> Scheduler::leased_locked(const std::string& lease_id) {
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

bool Scheduler::report(const std::string& lease_id, const kerf::v1::Progress* progress,
                       std::shared_ptr<const kerf::v1::Snapshot> snapshot) {
  std::shared_ptr<Active> active;
  bool stop = false;
  {
    std::lock_guard lock(mutex_);
    active = leased_locked(lease_id);
    if (progress != nullptr) *active->job.mutable_progress() = *progress;
    stop = active->stop;
  }
  if (progress != nullptr) active->feed->publish_progress(*progress);
  if (snapshot) active->feed->publish_snapshot(std::move(snapshot));
  return stop;
}

Job Scheduler::leased_job(const std::string& lease_id) {
  std::lock_guard lock(mutex_);
  return leased_locked(lease_id)->job;
}

void Scheduler::touch(const std::string& lease_id) {
  std::lock_guard lock(mutex_);
  leased_locked(lease_id);
}

Job Scheduler::complete(const std::string& lease_id, const std::function<RunOutcome(const Job&)>& outcome_of) {
  std::shared_ptr<Active> active;
  Job job;
  {
    std::lock_guard lock(mutex_);
    active = leased_locked(lease_id);
    leases_.erase(lease_id);
    active->lease_id.clear();
    lease_ended_.notify_all();
    job = active->job;
  }
  return finish(active, outcome_of(job));
}

void Scheduler::lease_watch_loop() {
  const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.lease_timeout_s));
  // Often enough for the long polls' deadlines and for an executor that left while it waited.
  const auto tick = std::clamp<Clock::duration>(timeout / 4, std::chrono::milliseconds(20), std::chrono::milliseconds(250));
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    stop_watch_.wait_for(lock, tick, [&] { return stopping_; });
    if (stopping_) break;
    Later later;
    serve_lease_waiters_locked(later);
    std::vector<std::pair<std::shared_ptr<Active>, std::string>> expired;
    for (auto it = leases_.begin(); it != leases_.end();) {
      const std::shared_ptr<Active>& active = active_.at(it->second);
      if (active->where == Executor::kInProcess || Clock::now() - active->heard < timeout) {
        ++it;
        continue;
      }
      std::fprintf(stderr, "kerf-server: %s: the lease of worker %s expired (no report for %s s)\n",
                   active->job.job_id().c_str(), active->job.worker().c_str(),
                   format_number(config_.lease_timeout_s).c_str());
      active->lease_id.clear();
      expired.emplace_back(active, it->first);
      it = leases_.erase(it);
    }
    if (!expired.empty()) lease_ended_.notify_all();
    lock.unlock();
    settle(later);
    for (const auto& [active, lease_id] : expired) abandon_lease(active, lease_id);
    lock.lock();
  }
}

}  // namespace kerf::server
