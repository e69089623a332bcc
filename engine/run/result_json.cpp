// The JSON object of `kerf-sim run --json`: the contract's fields first, then the diagnostics.
#include <cmath>
#include <string>

#include "run/model_version.h"
#include "run/scene_run.h"
#include "util/format.h"
#include "util/json_string.h"

namespace kerf {

namespace {

// Appends `"key": value, ` pieces; the caller closes the object.
class ObjectWriter {
 public:
  void raw(const char* key, const std::string& value) {
    if (!first_) text_.append(", ");
    first_ = false;
    text_.push_back('"');
    text_.append(key);
    text_.append("\": ");
    text_.append(value);
  }
  // JSON has no NaN or infinity: a value that is not finite is null.
  void number(const char* key, double x) { raw(key, std::isfinite(x) ? format_number(x) : "null"); }
  void integer(const char* key, long long x) { raw(key, std::to_string(x)); }
  void string(const char* key, const std::string& s) { raw(key, json_string(s)); }
  std::string close() { return "{" + text_ + "}"; }

 private:
  std::string text_;
  bool first_ = true;
};

}  // namespace

std::string result_json(const RunResult& r) {
  ObjectWriter w;
  w.number("removal_rate_m_per_s", r.removal_rate_m_per_s);
  w.number("removal_rate_stderr_m_per_s", r.removal_rate_stderr_m_per_s);
  w.number("rz_m", r.rz_m);
  w.number("preston_m2_per_n", r.preston_m2_per_n);
  w.number("sim_time_s", r.sim_time_s);
  w.integer("steps", r.steps);
  w.number("wall_s", r.wall_s);
  w.integer("removal_events", r.removal_events);
  w.string("state_digest", r.state_digest);
  w.number("dt_s", r.dt_s);
  w.string("time_step_reason", r.time_step_reason);
  w.number("energy_relative_residual", r.energy_relative_residual);
  w.number("max_overlap_fraction", r.max_overlap_fraction);
  w.string("stop_reason", r.stop_reason);
  w.raw("error", r.error.empty() ? "null" : json_string(r.error));
  std::string warnings = "[";
  for (size_t k = 0; k < r.warnings.size(); ++k) {
    if (k) warnings.append(", ");
    warnings.append(json_string(r.warnings[k]));
  }
  warnings.push_back(']');
  w.raw("warnings", warnings);
  w.raw("removal_rate_relative_error",
        r.removal_rate_relative_error >= 0.0 ? format_number(r.removal_rate_relative_error) : "null");
  w.integer("removal_rate_batches", r.removal_rate_batches);
  w.number("median_crack_depth_mean_m", r.median_crack_depth_mean_m);
  w.number("median_crack_depth_max_m", r.median_crack_depth_max_m);
  w.number("peak_surface_force_n", r.peak_surface_force_n);
  w.number("warmup_s", r.warmup_s);
  w.number("removed_depth_m", r.removed_depth_m);
  w.raw("rz_stationary", r.rz_stationary ? "true" : "false");
  w.number("integrator_max_position_correction", r.integrator_max_position_correction);
  w.number("integrator_max_velocity_correction", r.integrator_max_velocity_correction);
  w.string("model_version", kModelVersion);
  w.raw("scene", r.scene_json.empty() ? "null" : r.scene_json);
  return w.close();
}

}  // namespace kerf
