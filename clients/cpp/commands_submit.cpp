// kerf submit SCENE.json [--set k=v]... [--watch] [--json] [--no-cache] [--priority N]
//                        [--label k=v]... [--snapshots SECONDS]
#include <cstdio>

#include "commands.h"
#include "connection.h"
#include "error_report.h"
#include "output_json.h"
#include "output_text.h"
#include "scene_input.h"
#include "watch_stream.h"

namespace kerf::client {

int run_submit(const Command& command) {
  constexpr std::string_view kVerb = "submit";
  const SubmitOptions& options = command.submit;
  kerf::v1::SubmitRequest request;
  try {
    // Read before connecting: a bad file is reported whether or not a server is up.
    *request.mutable_scene() = read_scene_file(options.scene_path);
  } catch (const InputError& error) {
    return report_error(kVerb, error.what(), kExitUsage);
  }
  for (const std::string& assignment : options.overrides) request.add_overrides(assignment);
  request.set_priority(options.priority);
  for (const auto& [key, value] : options.labels) (*request.mutable_labels())[key] = value;
  request.set_snapshot_interval_s(options.snapshot_interval_s);
  request.set_skip_cache(options.skip_cache);

  Connection connection;
  if (const grpc::Status status = connect(command, connection); !status.ok()) {
    return report_error(kVerb, status);
  }
  grpc::ClientContext context;
  set_unary_deadline(context);
  kerf::v1::Job job;
  if (const grpc::Status status = connection.stub->Submit(&context, request, &job); !status.ok()) {
    return report_refused(kVerb, status, context);
  }

  if (!options.watch) {
    const std::string out =
        command.format == OutputFormat::kJson ? submitted_json(job) + "\n" : submitted_text(job);
    std::fputs(out.c_str(), stdout);
    return kExitOk;
  }
  // The id first, on stderr: after a Ctrl-C, `kerf watch JOB` re-attaches.
  std::fprintf(stderr, "job %s%s%s\n", job.job_id().c_str(), job.cached() ? " (cached)" : "",
               job.attached() ? " (attached)" : "");
  JobOutcome outcome;
  outcome.job = job;
  if (const grpc::Status status = follow_job(*connection.stub, job.job_id(), outcome);
      !status.ok()) {
    return report_error(kVerb, status);
  }
  // "cached" is the submit's answer (the stream's job events describe the same job).
  outcome.job.set_cached(job.cached());
  return print_outcome(command, outcome);
}

}  // namespace kerf::client
