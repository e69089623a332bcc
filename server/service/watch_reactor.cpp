#include "service/watch_reactor.h"

namespace kerf::server {

WatchReactor::WatchReactor(std::shared_ptr<JobFeed> feed, bool skip_snapshots)
    : feed_(std::move(feed)), link_(std::make_shared<Link>()) {
  cursor_.skip_snapshots = skip_snapshots;
  link_->reactor = this;
  feed_->subscribe(link_);  // wakes the link once: the job's current state goes out at once
}

void WatchReactor::Link::wake() {
  std::lock_guard lock(mutex);
  if (reactor != nullptr) reactor->pump_locked();
}

void WatchReactor::pump_locked() {
  if (writing_ || finished_) return;
  event_.Clear();
  switch (feed_->next(cursor_, event_)) {
    case JobFeed::Next::kEvent:
      writing_ = true;
      StartWrite(&event_);
      return;
    case JobFeed::Next::kEnd:
      finish_locked(grpc::Status::OK);
      return;
    case JobFeed::Next::kClosed:
      finish_locked(grpc::Status(grpc::StatusCode::UNAVAILABLE,
                                 "the server is shutting down; the job goes on after it restarts: watch it again then"));
      return;
    case JobFeed::Next::kNothing:
      return;
  }
}

void WatchReactor::finish_locked(grpc::Status status) {
  if (finished_) return;
  finished_ = true;
  Finish(std::move(status));
}

void WatchReactor::OnWriteDone(bool ok) {
  std::lock_guard lock(link_->mutex);
  writing_ = false;
  if (!ok || cancelled_) {
    finish_locked(grpc::Status(grpc::StatusCode::CANCELLED, "the watcher went away"));
    return;
  }
  pump_locked();
}

void WatchReactor::OnCancel() {
  std::lock_guard lock(link_->mutex);
  cancelled_ = true;
  // With a write outstanding, its OnWriteDone(false) follows and finishes the call.
  if (!writing_) finish_locked(grpc::Status(grpc::StatusCode::CANCELLED, "the watcher went away"));
}

void WatchReactor::OnDone() {
  {
    std::lock_guard lock(link_->mutex);
    link_->reactor = nullptr;
  }
  feed_->unsubscribe(link_.get());
  delete this;
}

}  // namespace kerf::server
