#include "leased_run.h"

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include "kerf/io/run_record.h"
#include "kerf/run/checkpoint_file.h"
#include "kerf/run/scene_run.h"
#include "kerf/spec/canonical_json.h"
#include "kerf/run/run_messages.h"
#include "service/random_id.h"
#include "kerf/util/format.h"

namespace kerf::worker {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kPieceBytes = 512 * 1024;  // a request may be 1 MiB at most
constexpr auto kCallDeadline = std::chrono::seconds(30);
constexpr auto kRetryFor = std::chrono::seconds(60);  // a server restarting, or a network blip

bool transient(const grpc::Status& status) {
  return status.error_code() == grpc::StatusCode::UNAVAILABLE ||
         status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED;
}

// A unary call, tried again for kRetryFor while the server is unreachable.
template <class Call>
grpc::Status with_retries(Call&& call) {
  const auto give_up = Clock::now() + kRetryFor;
  for (;;) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + kCallDeadline);
    const grpc::Status status = call(context);
    if (!transient(status) || Clock::now() > give_up) return status;
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
}

// Sends the run's latest progress and snapshot as they come, and a heartbeat when there is
// nothing new, on a thread of its own, so that the run never waits for the network. Only
// the latest of each is kept: a slow server gets fewer reports, never a backlog.
class Reporter {
 public:
  Reporter(kerf::v1::WorkerService::Stub& stub, std::string lease_id, double lease_timeout_s,
           const std::atomic<bool>& stopping, std::atomic<bool>& stop_run)
      : stub_(stub),
        lease_id_(std::move(lease_id)),
        // Several reports a lease timeout, so that one lost report does not lose the lease.
        heartbeat_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(std::clamp(lease_timeout_s / 5.0, 0.2, 5.0)))),
        stopping_(stopping),
        stop_run_(stop_run),
        thread_([this] { loop(); }) {}
  ~Reporter() { finish(); }

  void progress(const RunProgress& p) {
    std::lock_guard lock(mutex_);
    progress_ = to_message(p);
    changed_.notify_one();
  }
  void snapshot(const RunSnapshot& s) {
    kerf::v1::Snapshot message = to_message(s);
    std::lock_guard lock(mutex_);
    snapshot_ = std::move(message);
    changed_.notify_one();
  }
  // Sends what is left, then stops.
  void finish() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
      changed_.notify_one();
    }
    if (thread_.joinable()) thread_.join();
  }
  bool lost() const { return lost_; }

 private:
  void loop() {
    std::unique_lock lock(mutex_);
    Clock::time_point last_report = Clock::now();
    for (;;) {
      // Short waits, so that this worker's own stop reaches the run within a fifth of a second.
      changed_.wait_for(lock, std::chrono::milliseconds(200), [&] { return done_ || progress_ || snapshot_; });
      if (stopping_) stop_run_ = true;
      const bool news = progress_ || snapshot_;
      if (lost_ || (done_ && !news)) return;
      if (!news && Clock::now() - last_report < heartbeat_) continue;
      kerf::v1::ReportRequest request;
      request.set_lease_id(lease_id_);
      if (progress_) *request.mutable_progress() = std::move(*progress_);
      if (snapshot_) *request.mutable_snapshot() = std::move(*snapshot_);
      progress_.reset();
      snapshot_.reset();
      lock.unlock();
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
      kerf::v1::ReportResponse response;
      const grpc::Status status = stub_.Report(&context, request, &response);
      lock.lock();
      last_report = Clock::now();
      if (status.ok() && response.stop()) stop_run_ = true;
      if (status.error_code() == grpc::StatusCode::FAILED_PRECONDITION) {
        // The job was cancelled, or given to another worker: this run's work counts for nothing.
        std::fprintf(stderr, "kerf-worker: %s\n", status.error_message().c_str());
        lost_ = true;
        stop_run_ = true;
      }
      // Other failures (a server restarting): the next report tries again.
    }
  }

  kerf::v1::WorkerService::Stub& stub_;
  const std::string lease_id_;
  const Clock::duration heartbeat_;
  const std::atomic<bool>& stopping_;
  std::atomic<bool>& stop_run_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<kerf::v1::Progress> progress_;
  std::optional<kerf::v1::Snapshot> snapshot_;
  bool done_ = false;
  std::atomic<bool> lost_{false};
  std::thread thread_;  // last: it starts once the rest is built
};

// The record's bytes to the server, in pieces; an error status when they did not all arrive.
grpc::Status upload(kerf::v1::WorkerService::Stub& stub, const std::string& lease_id, const std::string& path,
                    std::int64_t& sent) {
  std::ifstream in(path, std::ios::binary);
  std::string piece(kPieceBytes, '\0');
  sent = 0;
  while (in) {
    in.read(piece.data(), static_cast<std::streamsize>(piece.size()));
    const std::streamsize got = in.gcount();
    if (got <= 0) break;
    kerf::v1::RecordChunk chunk;
    chunk.set_lease_id(lease_id);
    chunk.set_offset(sent);
    chunk.set_data(piece.data(), static_cast<std::size_t>(got));
    kerf::v1::UploadResponse response;
    const grpc::Status status = with_retries([&](grpc::ClientContext& c) { return stub.UploadRecord(&c, chunk, &response); });
    if (!status.ok()) return status;
    sent = response.received_bytes();
  }
  return grpc::Status::OK;
}

// The record of the job's earlier attempt, from the server into `path`; false if it did not all come.
bool download_resume_record(kerf::v1::WorkerService::Stub& stub, const std::string& lease_id, const std::string& path) {
  grpc::ClientContext context;
  kerf::v1::ResumeRecordRequest request;
  request.set_lease_id(lease_id);
  auto reader = stub.DownloadResumeRecord(&context, request);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  kerf::v1::ArtifactChunk chunk;
  std::int64_t received = 0, total = -1;
  while (reader->Read(&chunk)) {
    if (chunk.offset() != received) return false;
    out.write(chunk.data().data(), static_cast<std::streamsize>(chunk.data().size()));
    received += static_cast<std::int64_t>(chunk.data().size());
    total = chunk.total_bytes();
  }
  out.close();
  return reader->Finish().ok() && out && received == total;
}

// Where a leased job goes on from: the latest checkpoint of an earlier attempt, fetched from the
// server with its record (so that the new record carries the whole run). Nothing, and the run
// starts over, when there is none or it cannot be read.
void prepare_resume(kerf::v1::WorkerService::Stub& stub, const kerf::v1::LeaseResponse& lease,
                    const std::string& resume_path, RunControl& control) {
  if (!(lease.resume_from_s() > 0.0)) return;
  const kerf::v1::Job& job = lease.job();
  try {
    if (!download_resume_record(stub, lease.lease_id(), resume_path)) throw std::runtime_error("it did not all arrive");
    RecordedCheckpoint checkpoint = read_latest_checkpoint(resume_path);
    if (checkpoint.scene != canonical_json(job.scene())) throw std::runtime_error("its checkpoint is of another scene");
    control.resume_from = std::move(checkpoint.bytes);
    control.resume_record = resume_path;
    std::fprintf(stderr, "kerf-worker: %s: attempt %d goes on from the checkpoint at t = %s s\n", job.job_id().c_str(),
                 job.attempts(), format_number(checkpoint.t).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kerf-worker: %s: attempt %d starts over (the earlier attempt's record: %s)\n",
                 job.job_id().c_str(), job.attempts(), e.what());
  }
}

}  // namespace

LeaseEnd run_lease(kerf::v1::WorkerService::Stub& stub, const kerf::v1::LeaseResponse& lease,
                   const std::string& scratch, const std::atomic<bool>& stopping) {
  const kerf::v1::Job& job = lease.job();
  kerf::v1::CompleteRequest completion;
  completion.set_lease_id(lease.lease_id());
  // The id names files in the scratch folder: one not of a server's form (a path, say) is
  // refused before it names anything, and the job fails with why.
  if (!server::is_job_id(job.job_id())) {
    completion.set_failure("the job id '" + job.job_id().substr(0, 64) +
                           "' is not of a kerf-server's form (job- and 12 to 32 hexadecimal digits); the worker ran nothing");
    kerf::v1::CompleteResponse response;
    const grpc::Status status =
        with_retries([&](grpc::ClientContext& c) { return stub.Complete(&c, completion, &response); });
    return {status.ok(), status.ok() ? kerf::v1::JobState::Value_Name(response.job().state()) : "", completion.failure()};
  }
  std::atomic<bool> stop_run{false};
  RunControl control;
  control.stop = &stop_run;
  control.record_path = (std::filesystem::path(scratch) /
                         (job.job_id() + "-" + std::to_string(job.attempts()) + ".h5")).string();
  control.snapshot_interval_s = job.snapshot_interval_s();
  control.max_steps = lease.max_steps();
  const std::string resume_path = control.record_path + ".resume";
  std::error_code ignored;
  {
    // Reporting from the start: its heartbeats keep the lease while a large earlier record
    // downloads, which reports nothing itself.
    Reporter reporter(stub, lease.lease_id(), lease.lease_timeout_s(), stopping, stop_run);
    prepare_resume(stub, lease, resume_path, control);
    control.on_progress = [&](const RunProgress& p) { reporter.progress(p); };
    if (control.snapshot_interval_s > 0.0) control.on_snapshot = [&](const RunSnapshot& s) { reporter.snapshot(s); };
    try {
      const RunResult result = run_scene_or_start_over(job.scene(), control);
      *completion.mutable_result() = to_message(result);
      completion.set_unstable_error(result.error);
    } catch (const std::exception& e) {
      completion.set_failure(e.what());
    }
    reporter.finish();
    std::filesystem::remove(resume_path, ignored);
    if (reporter.lost()) {
      std::filesystem::remove(control.record_path, ignored);
      return {false, "", "the lease is no longer held: the job was cancelled, or given to another worker"};
    }
  }

  std::int64_t sent = 0;
  if (completion.failure().empty() && std::filesystem::exists(control.record_path)) {
    const grpc::Status status = upload(stub, lease.lease_id(), control.record_path, sent);
    if (!status.ok()) {
      std::filesystem::remove(control.record_path, ignored);
      return {false, "", "the run record could not be uploaded: " + status.error_message()};
    }
  }
  completion.set_record_bytes(sent);
  kerf::v1::CompleteResponse response;
  const grpc::Status status =
      with_retries([&](grpc::ClientContext& c) { return stub.Complete(&c, completion, &response); });
  std::filesystem::remove(control.record_path, ignored);
  if (!status.ok()) return {false, "", "the server did not take the result: " + status.error_message()};
  return {true, kerf::v1::JobState::Value_Name(response.job().state()),
          completion.failure().empty() ? "stop reason " + completion.result().stop_reason() : completion.failure()};
}

}  // namespace kerf::worker
