// The run loop of one scene: build the world from the resolved scene, step it to a stop
// criterion, measure, record, report. kerf-sim run and the server's workers both run scenes
// through here, so that a job on the server gives exactly what kerf-sim gives.
//
// Stop criteria, whichever comes first: run.sim_time_s of simulated time, run.wall_time_limit_s
// of wall time, run.target_rel_error reached by the removal rate's relative error, the stop
// flag (RunControl::stop), or the stability guard (stop_reason "unstable", the error named).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kerf/geometry/polygon.h"
#include "kerf/v1/scene.pb.h"

namespace kerf {

// Error against run time, as it stands: reported every output.progress_interval_s of wall time.
struct RunProgress {
  double sim_time_s = 0.0;
  double target_sim_time_s = 0.0;
  long long steps = 0;
  long long removal_events = 0;
  double removal_rate_m_per_s = 0.0;
  double removal_rate_stderr_m_per_s = 0.0;  // 0 until the estimator has enough batches
  double energy_relative_residual = 0.0;
  double integrator_max_position_correction = 0.0;  // m
  double wall_s = 0.0;
};

// The geometry at one moment, for live views.
struct RunSnapshot {
  double t = 0.0;
  std::vector<ConvexPolygon> surface;
  std::vector<ConvexPolygon> grains;
  ConvexPolygon wire;
  double window_length_m = 0.0;
};

struct RunControl {
  std::function<void(const RunProgress&)> on_progress;  // may be empty
  std::function<void(const RunSnapshot&)> on_snapshot;  // may be empty
  double snapshot_interval_s = 0.0;  // simulated time between on_snapshot calls; 0: none
  // Set by another thread (or a signal handler) to stop after the current step; checked
  // every 256 steps. The run then ends with stop_reason "interrupted" and a checkpoint.
  const std::atomic<bool>* stop = nullptr;
  std::string record_path;  // the HDF5 run record; empty: none
  // Wall time between checkpoints written into the record while running (0: only at the end),
  // so that a run killed midway can go on from its last checkpoint.
  double checkpoint_interval_wall_s = 0.0;
  std::vector<std::uint8_t> resume_from;  // a checkpoint (RecordedCheckpoint::bytes); empty: start
  // The record resume_from came from: its time series and snapshots before the checkpoint are
  // written into the new record first, so that it holds the whole run. Empty, or a record that
  // cannot be read (one killed while open): the new record starts at the checkpoint, and the
  // result says so in its warnings.
  std::string resume_record;
  // The most steps the run may reach, counted from t = 0 (a resumed run's earlier steps count);
  // 0: no cap. A server's guard against a scene that would run for ever: the run then stops
  // with stop_reason "step_limit" and says so in its error.
  long long max_steps = 0;
};

struct RunResult {
  // The estimate run.rate_estimator chooses (event_log by default; docs/model.md section 7.1).
  double removal_rate_m_per_s = 0.0;
  double removal_rate_stderr_m_per_s = 0.0;
  double removal_rate_relative_error = -1.0;  // < 0: not available
  // Both estimates, whichever is chosen: the staircase's batch means and the event log's.
  int removal_rate_batches = 0;
  double removal_rate_batch_means_m_per_s = 0.0;
  double removal_rate_batch_means_stderr_m_per_s = 0.0;  // 0: not available
  double removal_rate_event_log_m_per_s = 0.0;
  double removal_rate_event_log_stderr_m_per_s = 0.0;  // 0: fewer than 5 cascades
  long long removal_cascades = 0;
  double rz_m = 0.0;
  double preston_m2_per_n = 0.0;
  double sim_time_s = 0.0;
  long long steps = 0;
  double wall_s = 0.0;
  long long removal_events = 0;
  std::string state_digest;  // 16 hex digits
  double dt_s = 0.0;
  std::string time_step_reason;
  double energy_relative_residual = 0.0;
  double max_overlap_fraction = 0.0;
  std::string stop_reason;  // sim_time, wall_time_limit, target_rel_error, interrupted, unstable
  std::string error;        // the guard's message when unstable
  std::vector<std::string> warnings;
  double median_crack_depth_mean_m = 0.0;
  double median_crack_depth_max_m = 0.0;
  double peak_surface_force_n = 0.0;
  double integrator_max_position_correction = 0.0;
  double integrator_max_velocity_correction = 0.0;
  kerf::v1::Scene scene;  // the resolved scene it ran
  int grain_count = 0;
  int surface_blocks = 0;
  double warmup_s = 0.0;        // the start-up left out of the rates (measure/warmup.h)
  double removed_depth_m = 0.0;  // removed area / L
  bool rz_stationary = false;    // the removed depth is a few crater depths: Rz is the surface's
};

// Runs `resolved` (defaults filled in, validated). Throws std::runtime_error when the record
// cannot be written and std::invalid_argument when `resume_from` is not a checkpoint of this
// build; a numerical failure is not thrown but reported in the result.
RunResult run_scene(const kerf::v1::Scene& resolved, const RunControl& control);

// run_scene, except that a checkpoint of another build (resume_from refused with
// std::invalid_argument) is dropped, from `control` too, and the run starts over: what the
// server and its remote workers do with a job's earlier attempt. Anything else is thrown as
// run_scene throws it.
RunResult run_scene_or_start_over(const kerf::v1::Scene& resolved, RunControl& control);

}  // namespace kerf
