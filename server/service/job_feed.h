// What the watchers of one job see: its states in order, the latest progress, the latest
// snapshot, and at the end its result. Publishing never waits for a watcher, and a watcher
// that falls behind skips to the latest progress and snapshot, so the memory of a job is
// bounded whatever its watchers do: a slow or stalled client cannot grow the server.
//
// Each watcher keeps a Cursor (what it has been sent) and asks next() for the event after it
// whenever it can write; publishers wake() idle subscribers, outside the feed's lock, so a
// subscriber may call next() from wake() without deadlock.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "kerf/v1/service.pb.h"

namespace kerf::server {

class JobFeed {
 public:
  class Subscriber {
   public:
    virtual ~Subscriber() = default;
    virtual void wake() = 0;  // something new may be there; called without the feed's lock
  };

  struct Cursor {
    bool attached = false;        // the first call sends the current state only, not the history
    bool skip_snapshots = false;  // a watcher that asked for no snapshots
    std::size_t states_sent = 0;  // counting every state ever published
    std::uint64_t progress_seen = 0;
    std::uint64_t snapshot_seen = 0;
    bool result_sent = false;
  };

  enum class Next {
    kEvent,    // `out` holds the next event
    kNothing,  // nothing new yet: wait for wake()
    kEnd,      // everything was sent and the job is done: end the stream
    kClosed,   // the server is shutting down before the job is done
  };

  // A change of the job's state (or of its record: attempts, error). Kept in order.
  void publish_state(const kerf::v1::Job& job);
  void publish_progress(const kerf::v1::Progress& progress);  // replaces the previous one
  void publish_snapshot(std::shared_ptr<const kerf::v1::Snapshot> snapshot);  // replaces too
  // The job is done: its final state, and its result if it succeeded. Nothing is published after.
  void finish(const kerf::v1::Job& job, std::optional<kerf::v1::RunResult> result);
  // The server stops before the job is done; watchers are told to re-attach after a restart.
  void close();

  Next next(Cursor& cursor, kerf::v1::WatchEvent& out) const;

  void subscribe(std::shared_ptr<Subscriber> subscriber);
  void unsubscribe(const Subscriber* subscriber);
  std::size_t subscribers() const;

  // States kept for late watchers; beyond this the oldest are dropped (a job requeued many
  // times), and a watcher that had not seen them skips to the oldest kept.
  static constexpr std::size_t kMaxStates = 16;

 private:
  void wake_all();

  mutable std::mutex mutex_;
  std::vector<kerf::v1::Job> states_;
  std::size_t states_base_ = 0;  // how many states were dropped: cursors count from the first
  std::optional<kerf::v1::Progress> progress_;
  std::uint64_t progress_seq_ = 0;
  std::shared_ptr<const kerf::v1::Snapshot> snapshot_;
  std::uint64_t snapshot_seq_ = 0;
  std::optional<kerf::v1::RunResult> result_;
  bool finished_ = false;
  bool closed_ = false;
  std::vector<std::shared_ptr<Subscriber>> subscribers_;
};

}  // namespace kerf::server
