// The jobs of one server, as the services see them: submission (validation, limits, the
// cache check), reads (jobs, results, feeds, run records), cancellation, and the calls of
// remote executors. Knows nothing of gRPC (errors are ServiceError); job_service.h and
// worker_service.h put it on the network. It is three parts: the scheduler (scheduler.h: the
// queue, leases and states), the local executors (local_executors.h: the server's own threads,
// leasing like remote ones) and the record archive (record_archive.h: the run records).
//
// Every change of a job is written to the store before it is published, so that a job
// submitted is a job kept: after a restart, queued jobs run, and jobs that were running run
// again, from the checkpoint in their run record where it can be read.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "access/access.h"
#include "kerf/v1/worker.pb.h"
#include "service/job_feed.h"
#include "service/limits.h"
#include "service/local_executors.h"
#include "service/record_archive.h"
#include "service/scheduler.h"
#include "store/store.h"

namespace kerf::server {

struct JobManagerConfig {
  std::string data_dir;         // run records go to <data_dir>/runs/
  int local_executors = 1;      // the server's own threads that run jobs (kerf-server --workers)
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
  // The share of remote results (after their records passed worker_result_check.h) run again
  // on the server's own executors, whose digest must then be the worker's (kerf-server
  // --verify-fraction); 0: none. Needs local_executors >= 1.
  double verify_fraction = 0.0;
  // Finished jobs leave the job table this long after they ended, their results staying
  // (kerf-server --keep-jobs); 0: kept for ever.
  double keep_jobs_s = 0.0;
};

class JobManager {
 public:
  JobManager(store::Store& store, JobManagerConfig config);
  ~JobManager();  // shutdown()
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  // Takes up the jobs a previous server left queued or running, then starts the executors.
  void start();
  // Stops taking work, interrupts running jobs (each writes a checkpoint and goes back to the
  // queue in the store; remote workers are given stop_grace_s to send theirs back), closes the
  // live feeds, joins the local executors. Idempotent.
  void shutdown();

  // `owner`: the name of the submitting token (empty on a server without tokens); a new job
  // keeps it, and only its owner may cancel it. A submit that joins a queued or running job of
  // the same hash leaves that job's owner as it was.
  kerf::v1::Job submit(const kerf::v1::SubmitRequest& request, const std::string& owner = {});
  kerf::v1::Job get(const std::string& job_id);
  // A page of jobs (Store::list_jobs), running ones as they are now; a bad page token is
  // kInvalidArgument.
  kerf::v1::ListResponse list(const kerf::v1::ListRequest& request);
  // Cancels a queued or running job; a finished one is answered as it is (kNotFound if the
  // server does not know the id). A queued or finished job is returned at once. A running one
  // returns nothing: its executor stops the run (within 256 steps), records it CANCELLED and
  // then calls `answer` with it, on the executor's thread, so that no caller (a gRPC thread)
  // waits for the engine. A job leased to a remote worker ends CANCELLED at once (`answer` is
  // called before this returns); the worker's next call is refused and it drops the run.
  using CancelAnswer = Scheduler::CancelAnswer;
  std::optional<kerf::v1::Job> cancel(const std::string& job_id, CancelAnswer answer);
  // The same for `caller`: kPermissionDenied, naming the owner, for another token's job.
  std::optional<kerf::v1::Job> cancel(const std::string& job_id, const Caller& caller, CancelAnswer answer);
  // The same, waiting for a running job's answer.
  kerf::v1::Job cancel(const std::string& job_id, const Caller& caller = {});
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
  using WorkerLease = Scheduler::Lease;
  std::optional<WorkerLease> lease(const std::string& worker);  // none: no work now, or stopping
  // A long poll: the next queued job now, or the first queued within `wait_s`, given to
  // `answer`; nothing at the deadline, when the server stops, or once `gone` says the caller
  // left (its job then goes to the next waiting worker). `answer` is called exactly once,
  // never under the manager's lock, perhaps before this returns.
  using LeaseAnswer = Scheduler::LeaseAnswer;
  void lease_when_ready(const std::string& worker, double wait_s, std::function<bool()> gone, LeaseAnswer answer);
  // Publishes the progress and snapshot (either may be null); true: stop the run.
  bool report(const std::string& lease_id, const kerf::v1::Progress* progress, const kerf::v1::Snapshot* snapshot);
  // Appends a piece of the record at `offset`, which must be the bytes received so far
  // (kInvalidArgument otherwise; a piece received already is answered with the count);
  // returns the bytes received.
  std::int64_t upload(const std::string& lease_id, std::int64_t offset, std::string_view data);
  // Ends the lease with the run's outcome; the job as it is then (QUEUED again for a run
  // stopped without a cancel).
  kerf::v1::Job complete(const kerf::v1::CompleteRequest& request);
  double lease_timeout_s() const { return scheduler_.lease_timeout_s(); }
  long long max_job_steps() const { return config_.limits.max_job_steps; }
  // A remote worker whose result this server's own run did not repeat (Scheduler::barred).
  bool barred(const std::string& worker) const { return scheduler_.barred(worker); }

  // The latest checkpoint of a job's earlier attempts that is of this scene and readable, with
  // the record it is in: where a new attempt goes on from (none: it starts over).
  using ResumePoint = RecordArchive::ResumePoint;
  std::optional<ResumePoint> resume_point(const kerf::v1::Job& job) const { return archive_.resume_point(job); }
  // The record a leased job's worker goes on from (resume_point's); kNotFound when none.
  std::string resume_record(const std::string& lease_id);

  int local_executors() const { return executors_.count(); }
  std::size_t queued() const { return scheduler_.queued(); }
  std::size_t running() const { return scheduler_.running(); }

 private:
  kerf::v1::Job finished_job(const std::string& job_id);  // from the store; kNotFound
  std::optional<store::ResultRecord> stored_result(const kerf::v1::Job& job);  // a succeeded one

  store::Store& store_;
  JobManagerConfig config_;
  RecordArchive archive_;
  Scheduler scheduler_;
  LocalExecutors executors_;  // last: stopped first
};

}  // namespace kerf::server
