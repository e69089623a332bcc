// The jobs in flight of one server: the queue (priority, then submission order), identical
// work run once, the leases that hand a job to an executor, the long polls of executors waiting
// for work, and each job's state from QUEUED to its end. Every executor pulls: the server's own
// threads (local_executors.h) lease like a remote kerf-worker does (worker_service.h), report
// on their lease and complete it, and both end in the one finish() here.
//
// Every change of a job is written to the store (through the journal, outside the lock)
// before it is published to its watchers, so that a job submitted is a job kept.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <set>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "kerf/v1/service.pb.h"
#include "service/job_feed.h"
#include "service/job_journal.h"
#include "service/record_archive.h"
#include "store/store.h"

namespace kerf::server {

// How a run ended, wherever it ran: what finish() stores and publishes.
struct RunOutcome {
  std::string failure;         // the run could not be done: why (then nothing else counts)
  kerf::v1::RunResult result;  // otherwise its result, whatever the stop reason
  std::string unstable_error;  // why the run was refused, for stop_reason "unstable" or "step_limit"
  std::string record_path;     // the run record it wrote
  std::string host;            // where it ran (the result's host)
  // A remote result to be run again on the server's own executors before it is believed: the
  // digest the worker reported. The job is queued again instead of ending.
  std::string verify_digest;
};

struct SchedulerConfig {
  std::size_t max_queued = 1000;  // jobs waiting; a submit beyond is kQueueFull
  // A remote lease not heard from for this long expires (its job is queued again).
  double lease_timeout_s = 30.0;
  // How long a stopping server waits for its leases to come back (each executor is told to
  // stop, and completes with its checkpoint).
  double stop_grace_s = 10.0;
  // Finished jobs leave the job table this long after they ended (their results stay); 0: kept
  // for ever (kerf-server --keep-jobs).
  double keep_jobs_s = 0.0;
};

class Scheduler {
 public:
  // Where an executor runs. An in-process one is never lost: its lease does not expire, and a
  // cancel waits for it to stop the run and record it. A remote one may vanish at any moment:
  // its lease expires, and a cancel ends it at once.
  enum class Executor { kInProcess, kRemote };

  struct Lease {
    std::string lease_id;
    kerf::v1::Job job;
    std::shared_ptr<const std::atomic<bool>> stop;  // set when the run is to stop: a cancel, the server stopping
  };

  // A job found RUNNING at start-up this many times (its server died with it) fails instead.
  static constexpr int kMostServerDeaths = 2;

  Scheduler(store::Store& store, RecordArchive& archive, SchedulerConfig config);
  ~Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // Takes up the jobs a previous server left queued or running (queued again, in the store
  // too), then watches the leases.
  void start();
  // The first half of a stop: no more leases, every run told to stop, every long poll answered
  // with nothing, then up to stop_grace_s for the leases to complete.
  void begin_stop();
  // The second half, once the in-process executors are joined: the leases still out (remote
  // executors that did not answer) go back to the queue in the store; the feeds close.
  void end_stop();
  bool stopping() const;

  // A remote executor whose result the server's own run did not repeat: it is leased nothing
  // more until the server restarts.
  bool barred(const std::string& executor) const;

  // A new job (its id, hash, scene and priority set) into the queue, QUEUED; or, if the same
  // hash is in flight, that job, with `attached` set and its priority raised to the job's if it
  // still waits. kQueueFull over max_queued, kUnavailable when stopping, kInternal when the
  // store cannot keep it.
  kerf::v1::Job enqueue(kerf::v1::Job job);

  // A job in flight (queued or running), or one whose last change is still on its way to the
  // store; none: ask the store.
  std::optional<kerf::v1::Job> find(const std::string& job_id) const;
  // The same for each job of a page read from the store.
  void refresh(kerf::v1::ListResponse& page) const;
  std::shared_ptr<JobFeed> feed(const std::string& job_id) const;  // null: not in flight
  // Whether the job is queued or running (its records are in use).
  bool in_flight(const std::string& job_id) const;
  std::size_t queued() const;
  std::size_t running() const;

  // Cancels a job in flight. kNotInFlight: the caller answers from the store. kNow: a queued
  // job, `job` is its end (`answer` is not called). kAnswered: a running job; an in-process
  // run stops within 256 steps and is recorded CANCELLED, then `answer` is called with it on
  // the executor's thread; a remote lease ends at once (the executor's next call is refused),
  // and `answer` has been called before this returns.
  using CancelAnswer = std::function<void(const kerf::v1::Job&)>;
  struct CancelReply {
    enum Kind { kNotInFlight, kNow, kAnswered } kind;
    kerf::v1::Job job;
  };
  CancelReply cancel(const std::string& job_id, CancelAnswer answer);

  // The next queued job now, or the first queued within `wait_s`, given to `answer`: nothing
  // at the deadline, when the server stops, or once `gone` says the caller left (its job then
  // goes to the next waiting executor). `answer` is called exactly once, never under the lock,
  // perhaps before this returns. `executor` names who runs it (the job's worker field).
  using LeaseAnswer = std::function<void(std::optional<Lease>)>;
  void lease_when_ready(const std::string& executor, Executor where, double wait_s, std::function<bool()> gone,
                        LeaseAnswer answer);
  // Publishes the progress and snapshot (either may be null); true: stop the run. A lease that
  // is not held (expired, completed, cancelled, never given) is kFailedPrecondition, here and
  // below.
  bool report(const std::string& lease_id, const kerf::v1::Progress* progress,
              std::shared_ptr<const kerf::v1::Snapshot> snapshot);
  // The leased job, as the lease's call that keeps it alive.
  kerf::v1::Job leased_job(const std::string& lease_id);
  // The same call without the copy of the job (a record's piece: the lease is kept, and
  // kFailedPrecondition when it is not held).
  void touch(const std::string& lease_id);
  // Ends the lease; `outcome_of` then says, outside the lock and with no more calls on the
  // lease accepted, how the run ended; the job is finished with it. Returns the job then
  // (QUEUED again for a run stopped without a cancel).
  kerf::v1::Job complete(const std::string& lease_id, const std::function<RunOutcome(const kerf::v1::Job&)>& outcome_of);

  double lease_timeout_s() const { return config_.lease_timeout_s; }

 private:
  struct Active {
    kerf::v1::Job job;
    std::shared_ptr<JobFeed> feed = std::make_shared<JobFeed>();
    std::atomic<bool> stop{false};
    bool cancel_requested = false;
    std::vector<CancelAnswer> cancel_answers;  // of cancels waiting for the run to stop
    bool running = false;
    std::string lease_id;  // while leased
    Executor where = Executor::kInProcess;
    std::chrono::steady_clock::time_point heard;  // the lease's last call
  };
  struct QueueEntry {
    int priority;
    long long seq;
    std::string job_id;
    bool operator<(const QueueEntry& other) const;  // the max-heap order: priority, then FIFO
  };
  // What is done once the lock is let go and the journal flushed: publishing, answering.
  using Later = std::vector<std::function<void()>>;
  void settle(Later& later);

  void admit_locked(const kerf::v1::Job& job);
  void enqueue_locked(const std::shared_ptr<Active>& active);
  std::size_t queued_locked() const;
  // The next job of the queue leased to `executor` (one more attempt), or none.
  std::optional<Lease> lease_locked(const std::string& executor, Executor where, Later& later);
  // Pairs waiting executors with queued jobs, and answers those that left or waited long
  // enough (all of them when stopping).
  void serve_lease_waiters_locked(Later& later);
  void serve_lease_waiters();  // after anything that queues a job
  std::shared_ptr<Active> leased_locked(const std::string& lease_id);
  // Ends a lease that will bring no record (an expiry, a cancel): its job stops as a run
  // stopped midway.
  void abandon_lease(const std::shared_ptr<Active>& active, const std::string& lease_id);
  // Stores the outcome and publishes the job's end; a run interrupted by a stop (not a cancel)
  // goes back to the queue instead. Answers the cancels waiting for it.
  kerf::v1::Job finish(const std::shared_ptr<Active>& active, const RunOutcome& outcome);
  // The result row of a run that ended with a result; "" or why it could not be stored.
  std::string store_result(const kerf::v1::Job& job, const RunOutcome& outcome);
  void lease_watch_loop();  // expires remote leases, serves the long polls' deadlines
  // Removes the finished jobs past keep_jobs_s from the store, at most once a minute.
  void forget_old_jobs();

  struct LeaseWaiter {
    std::string executor;
    Executor where;
    std::chrono::steady_clock::time_point deadline;
    std::function<bool()> gone;
    LeaseAnswer answer;
  };

  store::Store& store_;
  RecordArchive& archive_;
  JobJournal journal_;
  SchedulerConfig config_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Active>> active_;  // queued or running, by id
  std::map<std::string, std::string> in_flight_;           // hash -> job id
  std::vector<QueueEntry> queue_;                          // a heap
  std::map<std::string, std::string> leases_;              // lease id -> job id
  std::set<std::string> barred_;                           // remote executors given no more work
  std::deque<LeaseWaiter> lease_waiters_;                  // long polls waiting for work, oldest first
  std::condition_variable stop_watch_;                     // wakes lease_watch_loop to stop
  std::condition_variable lease_ended_;                    // a stopping server waits on it
  long long next_seq_ = 0;
  std::atomic<double> jobs_forgotten_at_{0.0};  // unix time of the last forget_old_jobs
  bool stopping_ = false;
  bool started_ = false;
  bool ended_ = false;
  std::thread watch_;
};

}  // namespace kerf::server
