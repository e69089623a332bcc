#include "kerf/run/run_messages.h"

#include "kerf/run/model_version.h"

namespace kerf {

namespace {

void fill(kerf::v1::Polygon& out, const ConvexPolygon& polygon) {
  out.mutable_x()->Reserve(polygon.size());
  out.mutable_y()->Reserve(polygon.size());
  for (const Vec2& v : polygon.vertices()) {
    out.add_x(v.x);
    out.add_y(v.y);
  }
}

void fill(kerf::v1::Polygon& out, const Ring& ring) {
  out.mutable_x()->Reserve(static_cast<int>(ring.size()));
  out.mutable_y()->Reserve(static_cast<int>(ring.size()));
  for (const auto& [x, y] : ring) {
    out.add_x(x);
    out.add_y(y);
  }
}

}  // namespace

kerf::v1::Progress to_message(const RunProgress& p) {
  kerf::v1::Progress out;
  out.set_sim_time_s(p.sim_time_s);
  out.set_target_sim_time_s(p.target_sim_time_s);
  out.set_steps(p.steps);
  out.set_removal_events(p.removal_events);
  out.set_removal_rate_m_per_s(p.removal_rate_m_per_s);
  out.set_removal_rate_stderr_m_per_s(p.removal_rate_stderr_m_per_s);
  out.set_energy_relative_residual(p.energy_relative_residual);
  out.set_integrator_max_position_correction(p.integrator_max_position_correction);
  out.set_wall_s(p.wall_s);
  return out;
}

kerf::v1::Snapshot to_message(const RunSnapshot& s) {
  kerf::v1::Snapshot out;
  out.set_t(s.t);
  for (const ConvexPolygon& p : s.surface) fill(*out.add_surface(), p);
  for (const ConvexPolygon& p : s.grains) fill(*out.add_grains(), p);
  fill(*out.mutable_wire(), s.wire);
  out.set_window_length_m(s.window_length_m);
  return out;
}

kerf::v1::Snapshot to_message(const RecordedSnapshot& s, double window_length_m) {
  kerf::v1::Snapshot out;
  out.set_t(s.t);
  for (const Ring& p : s.surface) fill(*out.add_surface(), p);
  for (const Ring& p : s.grains) fill(*out.add_grains(), p);
  fill(*out.mutable_wire(), s.wire);
  out.set_window_length_m(window_length_m);
  return out;
}

kerf::v1::RunResult to_message(const RunResult& r) {
  kerf::v1::RunResult out;
  out.set_removal_rate_m_per_s(r.removal_rate_m_per_s);
  out.set_removal_rate_stderr_m_per_s(r.removal_rate_stderr_m_per_s);
  out.set_rz_m(r.rz_m);
  out.set_preston_m2_per_n(r.preston_m2_per_n);
  out.set_sim_time_s(r.sim_time_s);
  out.set_steps(r.steps);
  out.set_wall_s(r.wall_s);
  out.set_removal_events(r.removal_events);
  out.set_state_digest(r.state_digest);
  out.set_dt_s(r.dt_s);
  out.set_time_step_reason(r.time_step_reason);
  out.set_energy_relative_residual(r.energy_relative_residual);
  out.set_max_overlap_fraction(r.max_overlap_fraction);
  out.set_stop_reason(r.stop_reason);
  if (!r.error.empty()) out.set_error(r.error);
  for (const std::string& warning : r.warnings) out.add_warnings(warning);
  // Negative: not measured (no batches yet).
  if (r.removal_rate_relative_error >= 0.0) out.set_removal_rate_relative_error(r.removal_rate_relative_error);
  out.set_removal_rate_batches(r.removal_rate_batches);
  out.set_removal_rate_batch_means_m_per_s(r.removal_rate_batch_means_m_per_s);
  out.set_removal_rate_batch_means_stderr_m_per_s(r.removal_rate_batch_means_stderr_m_per_s);
  out.set_removal_rate_event_log_m_per_s(r.removal_rate_event_log_m_per_s);
  out.set_removal_rate_event_log_stderr_m_per_s(r.removal_rate_event_log_stderr_m_per_s);
  out.set_removal_cascades(r.removal_cascades);
  out.set_median_crack_depth_mean_m(r.median_crack_depth_mean_m);
  out.set_median_crack_depth_max_m(r.median_crack_depth_max_m);
  out.set_peak_surface_force_n(r.peak_surface_force_n);
  out.set_warmup_s(r.warmup_s);
  out.set_removed_depth_m(r.removed_depth_m);
  out.set_rz_stationary(r.rz_stationary);
  out.set_integrator_max_position_correction(r.integrator_max_position_correction);
  out.set_integrator_max_velocity_correction(r.integrator_max_velocity_correction);
  out.set_model_version(kModelVersion);
  if (r.scene.ByteSizeLong() > 0) *out.mutable_scene() = r.scene;
  return out;
}

}  // namespace kerf
