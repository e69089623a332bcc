// The jobs of one server: submission (validation, limits, the cache check, deduplication of
// identical work in flight), the queue, the worker pool that runs the engine, cancellation,
// recovery after a restart and a graceful stop. Knows nothing of gRPC (errors are
// ServiceError); job_service.h puts it on the network.
//
// Every change of a job is written to the store before it is published, so that a job
// submitted is a job kept: after a restart, queued jobs run, and jobs that were running run
// again, from the checkpoint in their run record where it can be read.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "io/run_record.h"
#include "kerf/v1/worker.pb.h"
#include "service/job_feed.h"
#include "service/limits.h"
#include "store/store.h"

namespace kerf::server {

struct JobManagerConfig {
  std::string data_dir;         // run records go to <data_dir>/runs/
  int workers = 1;
  ServerLimits limits;
  std::string host;             // recorded with each result
  double checkpoint_interval_wall_s = 30.0;  // checkpoints into a running job's record
  // The disk the run records of finished work may take (record_pruner.h); 0: no limit.
  std::uintmax_t max_record_bytes = 0;
  // A remote worker's lease not reported on for this long expires (its job is queued again).
  double lease_timeout_s = 30.0;
  // How long a stopping server waits for its remote workers to hand their runs back (each is
  // told to stop in its next report, and sends its record with a checkpoint).
  double stop_grace_s = 10.0;
};

class JobManager {
 public:
  JobManager(store::Store& store, JobManagerConfig config);
  ~JobManager();  // shutdown()
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  // Takes up the jobs a previous server left queued or running, then starts the workers.
  void start();
  // Stops taking work, interrupts running jobs (each writes a checkpoint and goes back to the
  // queue in the store; remote workers are given stop_grace_s to send theirs back), closes the
  // live feeds, joins the workers. Idempotent.
  void shutdown();

  kerf::v1::Job submit(const kerf::v1::SubmitRequest& request);
  kerf::v1::Job get(const std::string& job_id);
  // A page of jobs (Store::list_jobs), running ones as they are now; a bad page token is
  // kInvalidArgument.
  kerf::v1::ListResponse list(const kerf::v1::ListRequest& request);
  // Cancels a queued or running job; a finished one is answered as it is (kNotFound if the
  // server does not know the id). A queued or finished job is returned at once. A running one
  // returns nothing: its worker stops the run (within 256 steps), records it CANCELLED and
  // then calls `answer` with it, on the worker's thread, so that no caller (a gRPC thread)
  // waits for the engine. A job leased to a remote worker ends CANCELLED at once (`answer` is
  // called before this returns); the worker's next call is refused and it drops the run.
  using CancelAnswer = std::function<void(const kerf::v1::Job&)>;
  std::optional<kerf::v1::Job> cancel(const std::string& job_id, CancelAnswer answer);
  // The same, waiting for a running job's answer.
  kerf::v1::Job cancel(const std::string& job_id);
  kerf::v1::ResultResponse result(const std::string& job_id);
  // A page of the result database (Store::query, pages of limits.max_query_rows at most).
  kerf::v1::QueryResultsResponse query(const kerf::v1::QueryResultsRequest& request);
  // The feed of a job: live while it is queued or running, a finished one otherwise.
  std::shared_ptr<JobFeed> feed(const std::string& job_id);
  // The path of a succeeded job's run record. Throws kNotFound / kFailedPrecondition.
  std::string artifact_path(const std::string& job_id);

  // Remote workers (kerf-worker; worker.proto's calls, put on the network by
  // worker_service.h). A worker leases the next queued job, reports on it, uploads its record
  // and completes it; a lease not heard from for lease_timeout_s expires and its job is
  // queued again. A call on a lease that is not held (expired, completed, cancelled, or never
  // given) is kFailedPrecondition.
  struct WorkerLease {
    std::string lease_id;
    kerf::v1::Job job;
  };
  std::optional<WorkerLease> lease(const std::string& worker);  // none: no work now, or stopping
  // A long poll: the next queued job now, or the first queued within `wait_s`, given to
  // `answer`; nothing at the deadline, when the server stops, or once `gone` says the caller
  // left (its job then goes to the next waiting worker). `answer` is called exactly once,
  // never under the manager's lock, perhaps before this returns.
  using LeaseAnswer = std::function<void(std::optional<WorkerLease>)>;
  void lease_when_ready(const std::string& worker, double wait_s, std::function<bool()> gone, LeaseAnswer answer);
  // Publishes the progress and snapshot (either may be null); true: stop the run.
  bool report(const std::string& lease_id, const kerf::v1::Progress* progress, const kerf::v1::Snapshot* snapshot);
  // Appends a piece of the record at `offset`, which must be the bytes received so far
  // (kInvalidArgument otherwise); returns the bytes received.
  std::int64_t upload(const std::string& lease_id, std::int64_t offset, std::string_view data);
  // Ends the lease with the run's outcome; the job as it is then (QUEUED again for a run
  // stopped without a cancel).
  kerf::v1::Job complete(const kerf::v1::CompleteRequest& request);
  double lease_timeout_s() const { return config_.lease_timeout_s; }

  // The latest checkpoint of a job's earlier attempts that is of this scene and readable, with
  // the record it is in: where a new attempt goes on from (none: it starts over).
  struct ResumePoint {
    std::string record_path;
    RecordedCheckpoint checkpoint;
  };
  std::optional<ResumePoint> resume_point(const kerf::v1::Job& job) const;
  // The record a leased job's worker goes on from (resume_point's); kNotFound when none.
  std::string resume_record(const std::string& lease_id);

  int workers() const { return config_.workers; }
  std::size_t queued() const;
  std::size_t running() const;

 private:
  struct Active {
    kerf::v1::Job job;
    std::shared_ptr<JobFeed> feed = std::make_shared<JobFeed>();
    std::atomic<bool> stop{false};
    bool cancel_requested = false;
    std::vector<CancelAnswer> cancel_answers;  // of cancels waiting for the run to stop
    bool running = false;
    // Leased to a remote worker (empty: run here, or not running).
    std::string lease_id;
    std::chrono::steady_clock::time_point heard;  // the lease's last call
    std::mutex upload_mutex;                      // one piece at a time; guards the three below
    std::string upload_lease;                     // the lease whose record is arriving
    std::string upload_path;                      // the record as it arrives
    std::int64_t uploaded = 0;
    // Ends the upload of a lease that ends without its record (a cancel, an expiry).
    void discard_upload();
  };
  struct QueueEntry {
    int priority;
    long long seq;
    std::string job_id;
    bool operator<(const QueueEntry& other) const;  // the max-heap order: priority, then FIFO
  };

  // How a run ended, wherever it ran: what finish_job stores and publishes.
  struct Outcome {
    std::string failure;         // the run could not be done: why (then nothing else counts)
    kerf::v1::RunResult result;  // otherwise its result, whatever the stop reason
    std::string unstable_error;  // the stability guard's message, for stop_reason "unstable"
    std::string record_path;     // the run record it wrote
    std::string host;            // where it ran (the result's host)
  };

  void worker_loop();
  // The next job of the queue marked RUNNING on `worker` (one more attempt), or null.
  std::shared_ptr<Active> take_next_locked(const std::string& worker);
  void run_job(const std::shared_ptr<Active>& active);
  // Stores the outcome and publishes the job's end; a run interrupted by a stop (not a
  // cancel) goes back to the queue instead. Answers the cancels waiting for it.
  void finish_job(const std::shared_ptr<Active>& active, const Outcome& outcome);
  // A queued job into memory: its feed, the in-flight map, the queue.
  void admit_locked(const kerf::v1::Job& job);
  void enqueue_locked(std::shared_ptr<Active> active);
  std::size_t queued_locked() const;
  void save(const kerf::v1::Job& job);
  struct LeaseWaiter {
    std::string worker;
    std::chrono::steady_clock::time_point deadline;
    std::function<bool()> gone;
    LeaseAnswer answer;
  };
  using Answers = std::vector<std::function<void()>>;  // to be called once the lock is let go
  std::optional<WorkerLease> lease_locked(const std::string& worker);
  // Pairs waiting workers with queued jobs, and answers the waiters that left or waited long
  // enough (all of them when the server stops).
  Answers serve_lease_waiters_locked();
  // serve_lease_waiters_locked, then its answers: after anything that queues a job.
  void serve_lease_waiters();
  // The leased job of `lease_id`, or kFailedPrecondition.
  std::shared_ptr<Active> leased_locked(const std::string& lease_id);
  // Expires the leases not heard from for lease_timeout_s, until the server stops.
  void lease_watch_loop();
  // Requeues, in the store, the jobs still leased when the server stops.
  void release_leases_locked();
  std::filesystem::path runs_dir() const;  // <data-dir>/runs, where the run records are
  std::string record_path(const kerf::v1::Job& job, int attempt) const;
  // A finished job's earlier attempts' records: its last one carries what they held.
  void remove_earlier_attempts(const kerf::v1::Job& job);
  // Deletes the oldest records of finished work while <data-dir>/runs is over its budget.
  void prune_records();
  void remove_partial_uploads();  // at start-up: what an earlier server left in mid-upload
  kerf::v1::Job finished_job(const std::string& job_id);  // from the store; kNotFound
  std::optional<store::ResultRecord> stored_result(const kerf::v1::Job& job);  // a succeeded one

  store::Store& store_;
  JobManagerConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable work_ready_;
  std::map<std::string, std::shared_ptr<Active>> active_;  // queued or running, by id
  std::map<std::string, std::string> in_flight_;           // hash -> job id
  std::vector<QueueEntry> queue_;                          // a heap
  std::map<std::string, std::string> leases_;              // lease id -> job id
  std::deque<LeaseWaiter> lease_waiters_;                  // long polls waiting for work, oldest first
  std::condition_variable stopping_now_;                   // wakes lease_watch_loop
  std::condition_variable lease_ended_;                    // a stopping server waits on it
  long long next_seq_ = 0;
  bool stopping_ = false;
  bool started_ = false;
  std::mutex prune_mutex_;  // one pruning at a time (two workers may finish together)
  std::vector<std::thread> threads_;
};

}  // namespace kerf::server
