// kerf watch JOB [--json] and kerf result JOB [--json]: the same report of a job's end, from
// the Watch stream (waiting for it) or from GetResult (not waiting).
#include <cstdio>

#include "commands.h"
#include "connection.h"
#include "error_report.h"
#include "output_json.h"
#include "output_text.h"
#include "watch_stream.h"

namespace kerf::client {

int print_outcome(const Command& command, const JobOutcome& outcome) {
  if (command.format == OutputFormat::kJson) {
    std::fprintf(stdout, "%s\n", outcome_json(outcome).c_str());
  } else {
    std::fputs(outcome_text(outcome).c_str(), stdout);
  }
  return exit_code_for(outcome);
}

int run_watch(const Command& command) {
  constexpr std::string_view kVerb = "watch";
  Connection connection;
  if (const grpc::Status status = connect(command, connection); !status.ok()) {
    return report_error(kVerb, status);
  }
  JobOutcome outcome;
  if (const grpc::Status status = follow_job(*connection.stub, command.job_id, outcome);
      !status.ok()) {
    return report_error(kVerb, status);
  }
  return print_outcome(command, outcome);
}

int run_result(const Command& command) {
  constexpr std::string_view kVerb = "result";
  Connection connection;
  if (const grpc::Status status = connect(command, connection); !status.ok()) {
    return report_error(kVerb, status);
  }
  grpc::ClientContext context;
  set_unary_deadline(context);
  kerf::v1::GetResultRequest request;
  request.set_job_id(command.job_id);
  kerf::v1::ResultResponse response;
  if (const grpc::Status status = connection.stub->GetResult(&context, request, &response);
      !status.ok()) {
    return report_error(kVerb, status, exit_code_for_finished_job_call);
  }
  JobOutcome outcome;
  outcome.job = response.job();
  if (response.has_result()) outcome.result = response.result();
  if (!is_finished(outcome.job.state())) {
    std::string message = "job ";
    message.append(command.job_id)
        .append(" is ")
        .append(kerf::v1::JobState::Value_Name(outcome.job.state()))
        .append(", not finished (kerf watch waits for it)");
    return report_error(kVerb, message, kExitNotFinished);
  }
  return print_outcome(command, outcome);
}

}  // namespace kerf::client
