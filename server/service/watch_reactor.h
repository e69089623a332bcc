// The stream of one Watch: follows a JobFeed, writing one event at a time. When a write
// completes it asks the feed for the next event; when there is none it waits to be woken by
// the next publish. It never holds more than the one event it is writing, so a slow client
// costs the server one message, whatever the job publishes meanwhile.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <mutex>

#include "kerf/v1/service.pb.h"
#include "service/job_feed.h"

namespace kerf::server {

class WatchReactor final : public grpc::ServerWriteReactor<kerf::v1::WatchEvent> {
 public:
  WatchReactor(std::shared_ptr<JobFeed> feed, bool skip_snapshots);

  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;

 private:
  // What the feed holds to wake this watcher: outlives the reactor, which gRPC deletes.
  struct Link final : JobFeed::Subscriber {
    std::mutex mutex;  // guards the reactor's state below, and `reactor` itself
    WatchReactor* reactor = nullptr;
    void wake() override;
  };

  void pump_locked();
  void finish_locked(grpc::Status status);

  std::shared_ptr<JobFeed> feed_;
  std::shared_ptr<Link> link_;
  JobFeed::Cursor cursor_;
  kerf::v1::WatchEvent event_;  // the event being written
  bool writing_ = false;
  bool finished_ = false;
  bool cancelled_ = false;
};

// A streaming call refused before it starts: finishes at once with `status`.
template <class Message>
class RefusedStream final : public grpc::ServerWriteReactor<Message> {
 public:
  explicit RefusedStream(grpc::Status status) { this->Finish(std::move(status)); }
  void OnDone() override { delete this; }
};

}  // namespace kerf::server
