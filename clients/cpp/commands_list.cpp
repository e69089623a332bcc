// kerf list [--state S]... [--label k=v]... [--limit N] [--json]: the newest N jobs (100 unless
// told; 0: every job), fetched page by page
#include <cstdio>

#include "commands.h"
#include "connection.h"
#include "error_report.h"
#include "output_json.h"
#include "output_text.h"
#include "paging.h"

namespace kerf::client {

int run_list(const Command& command) {
  constexpr std::string_view kVerb = "list";
  kerf::v1::ListRequest request;
  for (const auto state : command.list.states) request.add_states(state);
  for (const auto& [key, value] : command.list.labels) (*request.mutable_labels())[key] = value;

  Connection connection;
  if (const grpc::Status status = connect(command, connection); !status.ok()) {
    return report_error(kVerb, status);
  }
  // The server answers a page at a time: follow the pages to --limit jobs, or to the end.
  kerf::v1::ListResponse response;
  const grpc::Status status = read_pages(
      request, command.list.limit,
      [&](grpc::ClientContext& context, const kerf::v1::ListRequest& r, kerf::v1::ListResponse* page) {
        return connection.stub->List(&context, r, page);
      },
      [](kerf::v1::ListResponse& page) { return page.mutable_jobs(); }, response);
  if (!status.ok()) return report_error(kVerb, status);
  if (command.format == OutputFormat::kJson) {
    std::fprintf(stdout, "%s\n", jobs_json(response).c_str());
  } else {
    std::fputs(jobs_table(response).c_str(), stdout);
  }
  return kExitOk;
}

}  // namespace kerf::client
