#include "output_json.h"

#include <map>

#include "kerf/json/json_text.h"
#include "kerf/json/message_json.h"
#include "result_columns.h"

namespace kerf::client {

namespace {

using Json = nlohmann::ordered_json;

Json error_or_null(const std::string& error) { return error.empty() ? Json(nullptr) : Json(error); }

Json cell_json(const Cell& cell) {
  switch (cell.kind) {
    case Cell::kText: return cell.text;
    case Cell::kReal: return json_number(cell.real);
    case Cell::kInteger: return cell.integer;
    case Cell::kMissing: return nullptr;
  }
  return nullptr;
}

}  // namespace

std::string submitted_json(const kerf::v1::Job& job) {
  return json_text(
      {{"job_id", job.job_id()}, {"hash", job.hash()}, {"cached", job.cached()}, {"attached", job.attached()}});
}

std::string outcome_json(const JobOutcome& outcome) {
  const kerf::v1::Job& job = outcome.job;
  Json j = {{"job_id", job.job_id()},
            {"hash", job.hash()},
            {"cached", job.cached()},
            {"state", kerf::v1::JobState::Value_Name(job.state())},
            {"error", error_or_null(job.error())}};
  j["result"] = outcome.result && job.state() == kerf::v1::JobState::SUCCEEDED ? message_json(*outcome.result)
                                                                                : Json(nullptr);
  return json_text(j);
}

std::string jobs_json(const kerf::v1::ListResponse& response) {
  Json jobs = Json::array();
  for (const kerf::v1::Job& job : response.jobs()) {
    // A protobuf map has no order; sorted keys make the output comparable.
    const std::map<std::string, std::string> labels(job.labels().begin(), job.labels().end());
    jobs.push_back({{"job_id", job.job_id()},
                    {"hash", job.hash()},
                    {"model_version", job.model_version()},
                    {"state", kerf::v1::JobState::Value_Name(job.state())},
                    {"cached", job.cached()},
                    {"priority", job.priority()},
                    {"labels", Json(labels)},
                    {"snapshot_interval_s", json_number(job.snapshot_interval_s())},
                    {"submitted_unix_s", json_number(job.submitted_unix_s())},
                    {"started_unix_s", json_number(job.started_unix_s())},
                    {"finished_unix_s", json_number(job.finished_unix_s())},
                    {"error", error_or_null(job.error())},
                    {"attempts", job.attempts()},
                    {"worker", job.worker()},
                    {"progress", message_json(job.progress())}});
  }
  return json_text(jobs);
}

std::string query_json(const kerf::v1::QueryResultsResponse& response) {
  Json rows = Json::array();
  for (const kerf::v1::ResultRow& row : response.rows()) {
    Json j = Json::object();
    for (const ResultColumn& column : result_columns()) j[column.field] = cell_json(column.value(row));
    j["scene"] = message_json(row.scene());
    j["result"] = message_json(row.result());
    rows.push_back(std::move(j));
  }
  return json_text(rows);
}

}  // namespace kerf::client
