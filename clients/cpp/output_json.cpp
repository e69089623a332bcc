#include "output_json.h"

#include <cmath>
#include <map>

#include <google/protobuf/util/json_util.h>

#include "result_columns.h"

namespace kerf::client {

namespace {

using Json = nlohmann::ordered_json;

// JSON has no NaN or infinity: a number that is not finite is null.
Json number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json error_or_null(const std::string& error) { return error.empty() ? Json(nullptr) : Json(error); }

Json progress_json(const kerf::v1::Progress& p) {
  return {{"sim_time_s", number(p.sim_time_s())},
          {"target_sim_time_s", number(p.target_sim_time_s())},
          {"steps", p.steps()},
          {"removal_events", p.removal_events()},
          {"removal_rate_m_per_s", number(p.removal_rate_m_per_s())},
          {"removal_rate_stderr_m_per_s", number(p.removal_rate_stderr_m_per_s())},
          {"energy_relative_residual", number(p.energy_relative_residual())},
          {"integrator_max_position_correction", number(p.integrator_max_position_correction())},
          {"wall_s", number(p.wall_s())}};
}

Json cell_json(const Cell& cell) {
  switch (cell.kind) {
    case Cell::kText: return cell.text;
    case Cell::kReal: return number(cell.real);
    case Cell::kInteger: return cell.integer;
    case Cell::kMissing: return nullptr;
  }
  return nullptr;
}

// JSON text from elsewhere (protobuf's printer, RunResult.json) as a value; null when it is
// empty or not JSON.
Json parsed(const std::string& text) {
  Json value = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  return value.is_discarded() ? Json(nullptr) : value;
}

Json scene_json(const kerf::v1::Scene& scene) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;  // the names of scene files and --set
  std::string json;
  if (!google::protobuf::util::MessageToJsonString(scene, &json, options).ok()) return nullptr;
  return parsed(json);
}

}  // namespace

std::string json_text(const nlohmann::ordered_json& value) {
  return value.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string submitted_json(const kerf::v1::Job& job) {
  return json_text(
      {{"job_id", job.job_id()}, {"hash", job.hash()}, {"cached", job.cached()}, {"attached", job.attached()}});
}

nlohmann::ordered_json run_result_json(const kerf::v1::RunResult& r) {
  if (Json stored = parsed(r.json()); stored.is_object()) return stored;
  return {{"removal_rate_m_per_s", number(r.removal_rate_m_per_s())},
          {"removal_rate_stderr_m_per_s", number(r.removal_rate_stderr_m_per_s())},
          {"rz_m", number(r.rz_m())},
          {"preston_m2_per_n", number(r.preston_m2_per_n())},
          {"sim_time_s", number(r.sim_time_s())},
          {"steps", r.steps()},
          {"wall_s", number(r.wall_s())},
          {"removal_events", r.removal_events()},
          {"state_digest", r.state_digest()},
          {"stop_reason", r.stop_reason()},
          {"energy_relative_residual", number(r.energy_relative_residual())},
          {"median_crack_depth_mean_m", number(r.median_crack_depth_mean_m())},
          {"median_crack_depth_max_m", number(r.median_crack_depth_max_m())}};
}

std::string outcome_json(const JobOutcome& outcome) {
  const kerf::v1::Job& job = outcome.job;
  Json j = {{"job_id", job.job_id()},
            {"hash", job.hash()},
            {"cached", job.cached()},
            {"state", kerf::v1::JobState::Value_Name(job.state())},
            {"error", error_or_null(job.error())}};
  j["result"] = outcome.result && job.state() == kerf::v1::JobState::SUCCEEDED ? run_result_json(*outcome.result)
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
                    {"snapshot_interval_s", number(job.snapshot_interval_s())},
                    {"submitted_unix_s", number(job.submitted_unix_s())},
                    {"started_unix_s", number(job.started_unix_s())},
                    {"finished_unix_s", number(job.finished_unix_s())},
                    {"error", error_or_null(job.error())},
                    {"attempts", job.attempts()},
                    {"worker", job.worker()},
                    {"progress", progress_json(job.progress())}});
  }
  return json_text(jobs);
}

std::string query_json(const kerf::v1::QueryResultsResponse& response) {
  Json rows = Json::array();
  for (const kerf::v1::ResultRow& row : response.rows()) {
    Json j = Json::object();
    for (const ResultColumn& column : result_columns()) j[column.field] = cell_json(column.value(row));
    j["scene"] = scene_json(row.scene());
    j["result"] = run_result_json(row.result());
    rows.push_back(std::move(j));
  }
  return json_text(rows);
}

}  // namespace kerf::client
