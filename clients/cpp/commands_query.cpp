// kerf query [--range FIELD=MIN:MAX]... [--grit F500]... [--model-version V|*] [--limit N]
//            [--json|--csv]: every matching row (or the newest N), fetched page by page
#include <cstdio>

#include "commands.h"
#include "connection.h"
#include "error_report.h"
#include "output_csv.h"
#include "output_json.h"
#include "output_text.h"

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
  if (const grpc::Status status = connect(command.server, connection); !status.ok()) {
    return report_error(kVerb, status);
  }
  // The server answers a page at a time: follow the pages to --limit rows, or to the end.
  const int wanted = command.query.limit;  // 0: every row
  kerf::v1::QueryResultsResponse response;
  do {
    request.set_limit(wanted > 0 ? wanted - response.rows_size() : 0);
    grpc::ClientContext context;
    set_unary_deadline(context);
    kerf::v1::QueryResultsResponse page;
    if (const grpc::Status status = connection.stub->QueryResults(&context, request, &page); !status.ok()) {
      return report_error(kVerb, status);
    }
    for (kerf::v1::ResultRow& row : *page.mutable_rows()) *response.add_rows() = std::move(row);
    request.set_page_token(page.next_page_token());
  } while (!request.page_token().empty() && (wanted == 0 || response.rows_size() < wanted));
  switch (command.format) {
    case OutputFormat::kJson: std::fprintf(stdout, "%s\n", query_json(response).c_str()); break;
    case OutputFormat::kCsv: std::fputs(query_csv(response).c_str(), stdout); break;
    case OutputFormat::kText: std::fputs(query_table(response).c_str(), stdout); break;
  }
  return kExitOk;
}

}  // namespace kerf::client
