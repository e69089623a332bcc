// kerf cancel JOB
#include <cstdio>

#include "commands.h"
#include "connection.h"
#include "error_report.h"

namespace kerf::client {

int run_cancel(const Command& command) {
  constexpr std::string_view kVerb = "cancel";
  Connection connection;
  if (const grpc::Status status = connect(command, connection); !status.ok()) {
    return report_error(kVerb, status);
  }
  grpc::ClientContext context;
  set_unary_deadline(context);
  kerf::v1::CancelRequest request;
  request.set_job_id(command.job_id);
  kerf::v1::Job job;
  if (const grpc::Status status = connection.stub->Cancel(&context, request, &job); !status.ok()) {
    return report_error(kVerb, status);
  }
  // The state the job is in now: CANCELLED, or the state it had already reached.
  std::fprintf(stdout, "job %s: %s\n", job.job_id().c_str(),
               kerf::v1::JobState::Value_Name(job.state()).c_str());
  return kExitOk;
}

}  // namespace kerf::client
