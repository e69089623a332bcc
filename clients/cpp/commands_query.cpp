// kerf query [--range FIELD=MIN:MAX]... [--grit F500]... [--model-version V|*] [--limit N]
//            [--json|--csv]: every matching row (or the newest N), fetched page by page
#include <cstdio>

#include "commands.h"
#include "connection.h"
#include "error_report.h"
#include "output_csv.h"
#include "output_json.h"
#include "output_text.h"
#include "paging.h"

namespace kerf::client {

int run_query(const Command& command) {
  constexpr std::string_view kVerb = "query";
  kerf::v1::QueryResultsRequest request;
  for (const RangeSpec& range : command.query.ranges) {
    kerf::v1::Range* out = request.add_ranges();
    out->set_field(range.field);
    if (range.min) out->set_min(*range.min);
    if (range.max) out->set_max(*range.max);
  }
  for (const std::string& grit : command.query.grits) request.add_grits(grit);
  request.set_model_version(command.query.model_version);

  Connection connection;
  if (const grpc::Status status = connect(command, connection); !status.ok()) {
    return report_error(kVerb, status);
  }
  // The server answers a page at a time: follow the pages to --limit rows, or to the end.
  kerf::v1::QueryResultsResponse response;
  const grpc::Status status = read_pages(
      request, command.query.limit,
      [&](grpc::ClientContext& context, const kerf::v1::QueryResultsRequest& r, kerf::v1::QueryResultsResponse* page) {
        return connection.stub->QueryResults(&context, r, page);
      },
      [](kerf::v1::QueryResultsResponse& page) { return page.mutable_rows(); }, response);
  if (!status.ok()) return report_error(kVerb, status);
  switch (command.format) {
    case OutputFormat::kJson: std::fprintf(stdout, "%s\n", query_json(response).c_str()); break;
    case OutputFormat::kCsv: std::fputs(query_csv(response).c_str(), stdout); break;
    case OutputFormat::kText: std::fputs(query_table(response).c_str(), stdout); break;
  }
  return kExitOk;
}

}  // namespace kerf::client
