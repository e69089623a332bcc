#include "output_csv.h"

#include "number_format.h"

namespace kerf::client {

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

std::string csv_row(const std::vector<std::string>& fields) {
  std::string out;
  for (size_t k = 0; k < fields.size(); ++k) {
    if (k > 0) out.push_back(',');
    out.append(csv_field(fields[k]));
  }
  out.push_back('\n');
  return out;
}

std::string csv_cell(const Cell& cell) {
  switch (cell.kind) {
    case Cell::kText: return cell.text;
    case Cell::kReal: return shortest(cell.real);
    case Cell::kInteger: return shortest(cell.integer);
    case Cell::kMissing: break;
  }
  return {};
}

std::string query_csv(const kerf::v1::QueryResultsResponse& response) {
  const auto& columns = result_columns();
  std::vector<std::string> fields;
  for (const ResultColumn& column : columns) fields.emplace_back(column.field);
  std::string out = csv_row(fields);
  for (const auto& row : response.rows()) {
    fields.clear();
    for (const ResultColumn& column : columns) fields.push_back(csv_cell(column.value(row)));
    out.append(csv_row(fields));
  }
  return out;
}

}  // namespace kerf::client
