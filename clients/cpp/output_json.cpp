#include "output_json.h"

#include <map>

#include <google/protobuf/util/json_util.h>

#include "result_columns.h"

namespace kerf::client {

namespace {

void write_error(JsonWriter& w, const std::string& error) {
  if (error.empty()) {
    w.null();
  } else {
    w.string(error);
  }
}

void write_progress(JsonWriter& w, const kerf::v1::Progress& p) {
  w.begin_object();
  w.key("sim_time_s").number(p.sim_time_s());
  w.key("target_sim_time_s").number(p.target_sim_time_s());
  w.key("steps").integer(p.steps());
  w.key("removal_events").integer(p.removal_events());
  w.key("removal_rate_m_per_s").number(p.removal_rate_m_per_s());
  w.key("removal_rate_stderr_m_per_s").number(p.removal_rate_stderr_m_per_s());
  w.key("energy_relative_residual").number(p.energy_relative_residual());
  w.key("integrator_max_position_correction").number(p.integrator_max_position_correction());
  w.key("wall_s").number(p.wall_s());
  w.end_object();
}

void write_cell(JsonWriter& w, const Cell& cell) {
  switch (cell.kind) {
    case Cell::kText: w.string(cell.text); break;
    case Cell::kReal: w.number(cell.real); break;
    case Cell::kInteger: w.integer(cell.integer); break;
    case Cell::kMissing: w.null(); break;
  }
}

void write_scene(JsonWriter& w, const kerf::v1::Scene& scene) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;  // the names of scene files and --set
  std::string json;
  if (google::protobuf::util::MessageToJsonString(scene, &json, options).ok()) {
    w.raw(json);
  } else {
    w.null();
  }
}

}  // namespace

std::string submitted_json(const kerf::v1::Job& job) {
  JsonWriter w;
  w.begin_object();
  w.key("job_id").string(job.job_id());
  w.key("hash").string(job.hash());
  w.key("cached").boolean(job.cached());
  w.key("attached").boolean(job.attached());
  w.end_object();
  return w.str();
}

void write_run_result(JsonWriter& w, const kerf::v1::RunResult& r) {
  if (r.json().find_first_not_of(" \t\r\n") != std::string::npos) {
    w.raw(r.json());
    return;
  }
  w.begin_object();
  w.key("removal_rate_m_per_s").number(r.removal_rate_m_per_s());
  w.key("removal_rate_stderr_m_per_s").number(r.removal_rate_stderr_m_per_s());
  w.key("rz_m").number(r.rz_m());
  w.key("preston_m2_per_n").number(r.preston_m2_per_n());
  w.key("sim_time_s").number(r.sim_time_s());
  w.key("steps").integer(r.steps());
  w.key("wall_s").number(r.wall_s());
  w.key("removal_events").integer(r.removal_events());
  w.key("state_digest").string(r.state_digest());
  w.key("stop_reason").string(r.stop_reason());
  w.key("energy_relative_residual").number(r.energy_relative_residual());
  w.key("median_crack_depth_mean_m").number(r.median_crack_depth_mean_m());
  w.key("median_crack_depth_max_m").number(r.median_crack_depth_max_m());
  w.end_object();
}

std::string outcome_json(const JobOutcome& outcome) {
  const kerf::v1::Job& job = outcome.job;
  JsonWriter w;
  w.begin_object();
  w.key("job_id").string(job.job_id());
  w.key("hash").string(job.hash());
  w.key("cached").boolean(job.cached());
  w.key("state").string(kerf::v1::JobState::Value_Name(job.state()));
  w.key("error");
  write_error(w, job.error());
  w.key("result");
  if (outcome.result && job.state() == kerf::v1::JobState::SUCCEEDED) {
    write_run_result(w, *outcome.result);
  } else {
    w.null();
  }
  w.end_object();
  return w.str();
}

std::string jobs_json(const kerf::v1::ListResponse& response) {
  JsonWriter w;
  w.begin_array();
  for (const kerf::v1::Job& job : response.jobs()) {
    w.begin_object();
    w.key("job_id").string(job.job_id());
    w.key("hash").string(job.hash());
    w.key("model_version").string(job.model_version());
    w.key("state").string(kerf::v1::JobState::Value_Name(job.state()));
    w.key("cached").boolean(job.cached());
    w.key("priority").integer(job.priority());
    w.key("labels").begin_object();
    // A protobuf map has no order; sorted keys make the output comparable.
    std::map<std::string, std::string> labels(job.labels().begin(), job.labels().end());
    for (const auto& [key, value] : labels) w.key(key).string(value);
    w.end_object();
    w.key("snapshot_interval_s").number(job.snapshot_interval_s());
    w.key("submitted_unix_s").number(job.submitted_unix_s());
    w.key("started_unix_s").number(job.started_unix_s());
    w.key("finished_unix_s").number(job.finished_unix_s());
    w.key("error");
    write_error(w, job.error());
    w.key("attempts").integer(job.attempts());
    w.key("worker").string(job.worker());
    w.key("progress");
    write_progress(w, job.progress());
    w.end_object();
  }
  w.end_array();
  return w.str();
}

std::string query_json(const kerf::v1::QueryResultsResponse& response) {
  JsonWriter w;
  w.begin_array();
  for (const kerf::v1::ResultRow& row : response.rows()) {
    w.begin_object();
    for (const ResultColumn& column : result_columns()) {
      w.key(column.field);
      write_cell(w, column.value(row));
    }
    w.key("scene");
    write_scene(w, row.scene());
    w.key("result");
    write_run_result(w, row.result());
    w.end_object();
  }
  w.end_array();
  return w.str();
}

}  // namespace kerf::client
