#include "watch_stream.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "connection.h"
#include "progress_bar.h"

namespace kerf::client {

namespace {

// The terminal's width in columns; 0 when stderr is not a terminal or does not say.
size_t terminal_width() {
  winsize size{};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &size) != 0) return 0;
  return size.ws_col;
}

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace

grpc::Status follow_job(kerf::v1::JobService::Stub& stub, const std::string& job_id,
                        JobOutcome& outcome) {
  ProgressBar bar(
      [](std::string_view text) {
        std::fwrite(text.data(), 1, text.size(), stderr);
        std::fflush(stderr);
      },
      ::isatty(STDERR_FILENO) == 1, 2.0, terminal_width());

  grpc::ClientContext context;  // no deadline: a run may last hours
  kerf::v1::WatchRequest request;
  request.set_job_id(job_id);
  request.set_skip_snapshots(true);  // the CLI shows progress, not geometry
  auto reader = stub.Watch(&context, request);
  kerf::v1::WatchEvent event;
  while (reader->Read(&event)) {
    switch (event.event_case()) {
      case kerf::v1::WatchEvent::kJob:
        outcome.job = event.job();
        bar.job(outcome.job, now_s());
        break;
      case kerf::v1::WatchEvent::kProgress:
        *outcome.job.mutable_progress() = event.progress();
        bar.progress(event.progress(), now_s());
        break;
      case kerf::v1::WatchEvent::kResult:
        outcome.result = event.result();
        break;
      case kerf::v1::WatchEvent::kSnapshot:  // for the dashboard; the CLI does not draw
      case kerf::v1::WatchEvent::EVENT_NOT_SET:
        break;
    }
  }
  const grpc::Status status = reader->Finish();
  bar.finish();
  if (!status.ok()) return status;

  const auto state = outcome.job.state();
  const bool complete = is_finished(state) &&
                        (state != kerf::v1::JobState::SUCCEEDED || outcome.result.has_value());
  if (complete) return grpc::Status::OK;

  grpc::ClientContext result_context;
  set_unary_deadline(result_context);
  kerf::v1::GetResultRequest result_request;
  result_request.set_job_id(job_id);
  kerf::v1::ResultResponse response;
  const grpc::Status result_status = stub.GetResult(&result_context, result_request, &response);
  if (result_status.ok() && is_finished(response.job().state())) {
    outcome.job = response.job();
    if (response.has_result()) outcome.result = response.result();
    return grpc::Status::OK;
  }
  if (!result_status.ok() && result_status.error_code() != grpc::StatusCode::FAILED_PRECONDITION) {
    return result_status;
  }
  std::string message = "the watch of job ";
  message.append(job_id).append(" ended before the job finished; `kerf watch ").append(job_id);
  message.append("` re-attaches");
  return grpc::Status(grpc::StatusCode::ABORTED, message);
}

}  // namespace kerf::client
