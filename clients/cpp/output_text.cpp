#include "output_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "number_format.h"
#include "result_columns.h"
#include "text_table.h"

namespace kerf::client {

namespace {

constexpr size_t kHashPrefix = 12;

std::string state_name(kerf::v1::JobState::Value state) {
  return kerf::v1::JobState::Value_Name(state);
}

void field_line(std::string& out, std::string_view name, std::string_view value) {
  std::string line(name);
  line.resize(std::max<size_t>(line.size() + 1, 18), ' ');
  line.append(value);
  out.append(line).push_back('\n');
}

std::string table_cell(const ResultColumn& column, const Cell& cell) {
  switch (cell.kind) {
    case Cell::kText:
      return column.field == "hash" ? cell.text.substr(0, kHashPrefix) : cell.text;
    case Cell::kReal: return compact(cell.real);
    case Cell::kInteger: return shortest(cell.integer);
    case Cell::kMissing: break;
  }
  return "-";
}

}  // namespace

std::string submitted_text(const kerf::v1::Job& job) {
  std::string out = job.job_id();
  out.push_back('\n');
  if (job.cached()) out.append("cached\n");
  if (job.attached()) out.append("attached\n");
  return out;
}

std::string outcome_text(const JobOutcome& outcome) {
  const kerf::v1::Job& job = outcome.job;
  std::string out = "job ";
  out.append(job.job_id()).append(": ").append(state_name(job.state()));
  if (job.cached()) out.append(" (cached)");
  if (!job.error().empty()) {
    // Kept on the state line (--json has the error exactly).
    std::string error = job.error();
    std::replace_if(error.begin(), error.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
    out.append(": ").append(error);
  }
  out.push_back('\n');
  field_line(out, "hash", job.hash());
  if (!outcome.result || job.state() != kerf::v1::JobState::SUCCEEDED) return out;
  const kerf::v1::RunResult& r = *outcome.result;
  std::string rate = compact(r.removal_rate_m_per_s());
  rate.append(" +- ").append(compact(r.removal_rate_stderr_m_per_s())).append(" m/s");
  field_line(out, "removal rate", rate);
  field_line(out, "Rz", compact(r.rz_m()) + " m");
  field_line(out, "Preston", compact(r.preston_m2_per_n()) + " m^2/N");
  std::string time = compact(r.sim_time_s());
  time.append(" s in ").append(shortest(r.steps())).append(" steps");
  field_line(out, "simulated time", time);
  field_line(out, "removal events", shortest(r.removal_events()));
  field_line(out, "wall time", compact(r.wall_s()) + " s");
  if (!r.stop_reason().empty()) field_line(out, "stop reason", r.stop_reason());
  if (!r.state_digest().empty()) field_line(out, "state digest", r.state_digest());
  return out;
}

std::string progress_percent(const kerf::v1::Progress& progress) {
  const double target = progress.target_sim_time_s();
  if (!(target > 0.0) || !std::isfinite(progress.sim_time_s())) return "-";
  const double percent = std::clamp(100.0 * progress.sim_time_s() / target, 0.0, 100.0);
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "%.1f%%", percent);
  return buffer;
}

std::string labels_text(const google::protobuf::Map<std::string, std::string>& labels) {
  const std::map<std::string, std::string> sorted(labels.begin(), labels.end());
  std::string out;
  for (const auto& [key, value] : sorted) {
    if (!out.empty()) out.push_back(',');
    out.append(key).append("=").append(value);
  }
  return out;
}

std::string jobs_table(const kerf::v1::ListResponse& response) {
  const std::vector<TableColumn> columns = {{"id"},       {"state"},     {"hash"},
                                            {"priority", true}, {"labels"}, {"submitted"},
                                            {"progress", true}};
  std::vector<std::vector<std::string>> rows;
  for (const kerf::v1::Job& job : response.jobs()) {
    rows.push_back({job.job_id(), state_name(job.state()), job.hash().substr(0, kHashPrefix),
                    shortest(std::int64_t{job.priority()}), labels_text(job.labels()),
                    utc_time(job.submitted_unix_s()), progress_percent(job.progress())});
  }
  return format_table(columns, rows);
}

std::string query_table(const kerf::v1::QueryResultsResponse& response) {
  std::vector<TableColumn> columns;
  std::vector<const ResultColumn*> shown;
  for (const ResultColumn& column : result_columns()) {
    if (column.title.empty()) continue;
    shown.push_back(&column);
    const bool text = column.field == "hash" || column.field == "grains.grit";
    columns.push_back({std::string(column.title), !text});
  }
  std::vector<std::vector<std::string>> rows;
  for (const kerf::v1::ResultRow& row : response.rows()) {
    std::vector<std::string> cells;
    for (const ResultColumn* column : shown) cells.push_back(table_cell(*column, column->value(row)));
    rows.push_back(std::move(cells));
  }
  return format_table(columns, rows);
}

}  // namespace kerf::client
