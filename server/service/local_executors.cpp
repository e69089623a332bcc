#include "service/local_executors.h"

#include <cstdio>
#include <future>

#include "kerf/run/scene_run.h"
#include "kerf/run/run_messages.h"
#include "kerf/util/format.h"

namespace kerf::server {

using kerf::v1::Job;

namespace {
// How long one lease request waits for work before the executor asks again (the scheduler's
// longest wait).
constexpr double kLeaseWaitS = 60.0;
}  // namespace

LocalExecutors::LocalExecutors(Scheduler& scheduler, RecordArchive& archive, LocalExecutorConfig config)
    : scheduler_(scheduler), archive_(archive), config_(std::move(config)) {
  if (config_.count < 0) config_.count = 0;  // 0: remote workers (kerf-worker) only
}

LocalExecutors::~LocalExecutors() { join(); }

void LocalExecutors::start() {
  if (!threads_.empty()) return;
  for (int k = 0; k < config_.count; ++k) threads_.emplace_back([this] { loop(); });
}

void LocalExecutors::join() {
  for (std::thread& t : threads_) t.join();
  threads_.clear();
}

void LocalExecutors::loop() {
  while (!scheduler_.stopping()) {
    std::promise<std::optional<Scheduler::Lease>> leased;
    std::future<std::optional<Scheduler::Lease>> next = leased.get_future();
    scheduler_.lease_when_ready(config_.host, Scheduler::Executor::kInProcess, kLeaseWaitS, nullptr,
                                [&leased](std::optional<Scheduler::Lease> lease) { leased.set_value(std::move(lease)); });
    if (std::optional<Scheduler::Lease> lease = next.get()) run(*lease);
  }
}

void LocalExecutors::run(const Scheduler::Lease& lease) {
  const Job& job = lease.job;
  RunControl control;
  control.stop = lease.stop.get();
  control.record_path = archive_.current_record_path(job);
  control.checkpoint_interval_wall_s = config_.checkpoint_interval_wall_s;
  control.snapshot_interval_s = job.snapshot_interval_s();
  control.max_steps = config_.max_job_steps;
  control.on_progress = [&](const RunProgress& p) {
    const kerf::v1::Progress message = to_message(p);
    scheduler_.report(lease.lease_id, &message, nullptr);
  };
  control.on_snapshot = [&](const RunSnapshot& s) {
    scheduler_.report(lease.lease_id, nullptr, std::make_shared<const kerf::v1::Snapshot>(to_message(s)));
  };
  // A job run before (the server stopped or died) goes on from the latest readable checkpoint.
  // A check of a worker's result runs from the start: the earlier attempt is the worker's.
  if (std::optional<RecordArchive::ResumePoint> resume =
          job.verify_digest().empty() ? archive_.resume_point(job) : std::nullopt) {
    std::fprintf(stderr, "kerf-server: %s: attempt %d resumes from its checkpoint at t = %s s\n", job.job_id().c_str(),
                 job.attempts(), format_number(resume->checkpoint.t).c_str());
    control.resume_from = std::move(resume->checkpoint.bytes);
    control.resume_record = resume->record_path;
  } else if (job.attempts() > 1) {
    std::fprintf(stderr, "kerf-server: %s: attempt %d starts over (no readable checkpoint)\n", job.job_id().c_str(),
                 job.attempts());
  }

  RunOutcome outcome;
  outcome.record_path = control.record_path;
  outcome.host = config_.host;
  try {
    const RunResult result = run_scene_or_start_over(job.scene(), control);
    outcome.result = to_message(result);
    outcome.unstable_error = result.error;
  } catch (const std::exception& e) {
    outcome.failure = e.what();
  }
  scheduler_.complete(lease.lease_id, [&outcome](const Job&) { return outcome; });
}

}  // namespace kerf::server
