// kerf download JOB [--out FILE]
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>

#include "artifact_file.h"
#include "commands.h"
#include "connection.h"
#include "error_report.h"

namespace kerf::client {

namespace {

// Ctrl-C during a download: remove the temporary file, then die of the signal as usual. The
// path is copied into a fixed buffer because a handler may only call async-signal-safe
// functions (unlink, signal, raise), not read a std::string.
char g_temp_path[4096];

extern "C" void remove_temp_and_die(int signal_number) {
  if (g_temp_path[0] != '\0') ::unlink(g_temp_path);
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

class InterruptCleanup {
 public:
  explicit InterruptCleanup(const std::string& temp_path) {
    if (temp_path.size() >= sizeof(g_temp_path)) return;
    std::memcpy(g_temp_path, temp_path.c_str(), temp_path.size() + 1);
    previous_int_ = std::signal(SIGINT, remove_temp_and_die);
    previous_term_ = std::signal(SIGTERM, remove_temp_and_die);
    armed_ = true;
  }
  ~InterruptCleanup() {
    if (!armed_) return;
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
    g_temp_path[0] = '\0';
  }
  InterruptCleanup(const InterruptCleanup&) = delete;
  InterruptCleanup& operator=(const InterruptCleanup&) = delete;

 private:
  bool armed_ = false;
  void (*previous_int_)(int) = SIG_DFL;
  void (*previous_term_)(int) = SIG_DFL;
};

}  // namespace

int run_download(const Command& command) {
  constexpr std::string_view kVerb = "download";
  Connection connection;
  if (const grpc::Status status = connect(command, connection); !status.ok()) {
    return report_error(kVerb, status);
  }
  try {
    AtomicFile file(command.out_path);
    const InterruptCleanup cleanup(file.temp_path());
    ChunkSequence sequence;
    grpc::ClientContext context;  // no deadline: a long run's record is large
    kerf::v1::DownloadArtifactRequest request;
    request.set_job_id(command.job_id);
    auto reader = connection.stub->DownloadArtifact(&context, request);
    kerf::v1::ArtifactChunk chunk;
    std::optional<std::string> problem;
    while (!problem && reader->Read(&chunk)) {
      problem = sequence.add(chunk);
      if (!problem) file.write(chunk.data());
    }
    if (problem) {
      context.TryCancel();  // stop the stream; Finish then returns CANCELLED, not ours to show
      reader->Finish();
      return report_error(kVerb, "DATA_LOSS: " + *problem, kExitOther);
    }
    if (const grpc::Status status = reader->Finish(); !status.ok()) {
      return report_error(kVerb, status, exit_code_for_finished_job_call);
    }
    if (const auto short_stream = sequence.end()) {
      return report_error(kVerb, "DATA_LOSS: " + *short_stream, kExitOther);
    }
    file.commit();
    std::fprintf(stdout, "%s %lld bytes\n", command.out_path.c_str(),
                 static_cast<long long>(sequence.received()));
    return kExitOk;
  } catch (const FileError& error) {
    return report_error(kVerb, error.what(), kExitOther);
  }
}

}  // namespace kerf::client
