// CSV for `kerf query --csv` (RFC 4180): a header of field names, one row per result,
// numbers spelled exactly so that a spreadsheet or pandas reads back the stored doubles.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "kerf/v1/service.pb.h"
#include "result_columns.h"

namespace kerf::client {

// A field, quoted when it holds a comma, a quote or a line break (quotes doubled).
std::string csv_field(std::string_view text);

// The fields joined by commas, ending in '\n' (not RFC 4180's "\r\n": Python's csv and
// pandas read either, and shell pipelines expect '\n').
std::string csv_row(const std::vector<std::string>& fields);

// A cell as CSV text: exact numbers, empty when missing.
std::string csv_cell(const Cell& cell);

// The header and every row of `response`.
std::string query_csv(const kerf::v1::QueryResultsResponse& response);

}  // namespace kerf::client
