// The JSON object of `kerf-sim run --json`: the contract's fields first, then the diagnostics.
#include <string>

#include "kerf/run/model_version.h"
#include "kerf/run/scene_run.h"
#include "kerf/util/json_text.h"

namespace kerf {

std::string result_json(const RunResult& r) {
  nlohmann::ordered_json j;
  j["removal_rate_m_per_s"] = json_number(r.removal_rate_m_per_s);
  j["removal_rate_stderr_m_per_s"] = json_number(r.removal_rate_stderr_m_per_s);
  j["rz_m"] = json_number(r.rz_m);
  j["preston_m2_per_n"] = json_number(r.preston_m2_per_n);
  j["sim_time_s"] = json_number(r.sim_time_s);
  j["steps"] = r.steps;
  j["wall_s"] = json_number(r.wall_s);
  j["removal_events"] = r.removal_events;
  j["state_digest"] = r.state_digest;
  j["dt_s"] = json_number(r.dt_s);
  j["time_step_reason"] = r.time_step_reason;
  j["energy_relative_residual"] = json_number(r.energy_relative_residual);
  j["max_overlap_fraction"] = json_number(r.max_overlap_fraction);
  j["stop_reason"] = r.stop_reason;
  j["error"] = r.error.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.error);
  j["warnings"] = r.warnings;
  // Negative: not measured (no batches yet).
  j["removal_rate_relative_error"] =
      r.removal_rate_relative_error >= 0.0 ? json_number(r.removal_rate_relative_error) : nullptr;
  j["removal_rate_batches"] = r.removal_rate_batches;
  j["removal_rate_batch_means_m_per_s"] = json_number(r.removal_rate_batch_means_m_per_s);
  j["removal_rate_batch_means_stderr_m_per_s"] = json_number(r.removal_rate_batch_means_stderr_m_per_s);
  j["removal_rate_event_log_m_per_s"] = json_number(r.removal_rate_event_log_m_per_s);
  j["removal_rate_event_log_stderr_m_per_s"] = json_number(r.removal_rate_event_log_stderr_m_per_s);
  j["removal_cascades"] = r.removal_cascades;
  j["median_crack_depth_mean_m"] = json_number(r.median_crack_depth_mean_m);
  j["median_crack_depth_max_m"] = json_number(r.median_crack_depth_max_m);
  j["peak_surface_force_n"] = json_number(r.peak_surface_force_n);
  j["warmup_s"] = json_number(r.warmup_s);
  j["removed_depth_m"] = json_number(r.removed_depth_m);
  j["rz_stationary"] = r.rz_stationary;
  j["integrator_max_position_correction"] = json_number(r.integrator_max_position_correction);
  j["integrator_max_velocity_correction"] = json_number(r.integrator_max_velocity_correction);
  j["model_version"] = kModelVersion;
  j["scene"] = r.scene_json.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json::parse(r.scene_json);
  return json_text(j);
}

}  // namespace kerf
