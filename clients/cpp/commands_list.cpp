// kerf list [--state S]... [--label k=v]... [--limit N] [--json]
#include <cstdio>

#include "commands.h"
#include "connection.h"
#include "error_report.h"
#include "output_json.h"
#include "output_text.h"

namespace kerf::client {

int run_list(const Command& command) {
  constexpr std::string_view kVerb = "list";
  kerf::v1::ListRequest request;
  for (const auto state : command.list.states) request.add_states(state);
  for (const auto& [key, value] : command.list.labels) (*request.mutable_labels())[key] = value;
  request.set_limit(command.list.limit);

  Connection connection;
  if (const grpc::Status status = connect(command.server, connection); !status.ok()) {
    return report_error(kVerb, status);
  }
  grpc::ClientContext context;
  set_unary_deadline(context);
  kerf::v1::ListResponse response;
  if (const grpc::Status status = connection.stub->List(&context, request, &response);
      !status.ok()) {
    return report_error(kVerb, status);
  }
  if (command.format == OutputFormat::kJson) {
    std::fprintf(stdout, "%s\n", jobs_json(response).c_str());
  } else {
    std::fputs(jobs_table(response).c_str(), stdout);
  }
  return kExitOk;
}

}  // namespace kerf::client
