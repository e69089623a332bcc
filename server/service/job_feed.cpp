#include "service/job_feed.h"

#include <algorithm>

namespace kerf::server {

void JobFeed::publish_state(const kerf::v1::Job& job) {
  {
    std::lock_guard lock(mutex_);
    if (finished_ || closed_) return;
    states_.push_back(job);
    if (states_.size() > kMaxStates) {
      states_.erase(states_.begin());
      ++states_base_;
    }
  }
  wake_all();
}

void JobFeed::publish_progress(const kerf::v1::Progress& progress) {
  {
    std::lock_guard lock(mutex_);
    if (finished_ || closed_) return;
    progress_ = progress;
    ++progress_seq_;
  }
  wake_all();
}

void JobFeed::publish_snapshot(std::shared_ptr<const kerf::v1::Snapshot> snapshot) {
  {
    std::lock_guard lock(mutex_);
    if (finished_ || closed_) return;
    snapshot_ = std::move(snapshot);
    ++snapshot_seq_;
  }
  wake_all();
}

void JobFeed::finish(const kerf::v1::Job& job, std::optional<kerf::v1::RunResult> result) {
  {
    std::lock_guard lock(mutex_);
    if (finished_ || closed_) return;
    states_.push_back(job);
    if (job.has_progress() && !progress_) {  // a job answered at once: its figures once
      progress_ = job.progress();
      ++progress_seq_;
    }
    result_ = std::move(result);
    finished_ = true;
  }
  wake_all();
}

void JobFeed::close() {
  {
    std::lock_guard lock(mutex_);
    if (finished_) return;
    closed_ = true;
  }
  wake_all();
}

JobFeed::Next JobFeed::next(Cursor& cursor, kerf::v1::WatchEvent& out) const {
  std::lock_guard lock(mutex_);
  const std::size_t published = states_base_ + states_.size();
  if (!cursor.attached && published > 0) {
    // A new watcher: the job as it is now comes first.
    cursor.attached = true;
    cursor.states_sent = published;
    *out.mutable_job() = states_.back();
    return Next::kEvent;
  }
  cursor.states_sent = std::max(cursor.states_sent, states_base_);
  // The final state goes after the last progress, so that a watcher sees the run's end
  // figures before it is told the job is done.
  const std::size_t before_final = finished_ ? published - 1 : published;
  if (cursor.states_sent < before_final) {
    *out.mutable_job() = states_[cursor.states_sent++ - states_base_];
    return Next::kEvent;
  }
  if (progress_seq_ > cursor.progress_seen) {
    cursor.progress_seen = progress_seq_;
    *out.mutable_progress() = *progress_;
    return Next::kEvent;
  }
  if (snapshot_seq_ > cursor.snapshot_seen && !cursor.skip_snapshots) {
    cursor.snapshot_seen = snapshot_seq_;
    *out.mutable_snapshot() = *snapshot_;
    return Next::kEvent;
  }
  if (closed_) return Next::kClosed;
  if (!finished_) return Next::kNothing;
  if (cursor.states_sent < published) {
    *out.mutable_job() = states_[cursor.states_sent++ - states_base_];
    return Next::kEvent;
  }
  if (result_ && !cursor.result_sent) {
    cursor.result_sent = true;
    *out.mutable_result() = *result_;
    return Next::kEvent;
  }
  return Next::kEnd;
}

void JobFeed::subscribe(std::shared_ptr<Subscriber> subscriber) {
  {
    std::lock_guard lock(mutex_);
    subscribers_.push_back(subscriber);
  }
  subscriber->wake();
}

void JobFeed::unsubscribe(const Subscriber* subscriber) {
  std::lock_guard lock(mutex_);
  std::erase_if(subscribers_, [&](const std::shared_ptr<Subscriber>& s) { return s.get() == subscriber; });
}

std::size_t JobFeed::subscribers() const {
  std::lock_guard lock(mutex_);
  return subscribers_.size();
}

void JobFeed::wake_all() {
  std::vector<std::shared_ptr<Subscriber>> to_wake;
  {
    std::lock_guard lock(mutex_);
    to_wake = subscribers_;
  }
  for (const auto& s : to_wake) s->wake();
}

}  // namespace kerf::server
