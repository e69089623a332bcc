#include "kerf/run/scene_run.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "kerf/io/run_record.h"
#include "measure/event_log_rate.h"
#include "measure/removal_rate.h"
#include "measure/roughness.h"
#include "kerf/run/checkpoint_file.h"
#include "run/run_checkpoint.h"
#include "kerf/spec/canonical_json.h"
#include "spec/scene_to_world.h"
#include "kerf/util/format.h"

namespace kerf {

namespace {

std::string hex64(std::uint64_t x) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(x));
  return buffer;
}

// The world of one scene with what a run reads from it: the surface position, the geometry.
class SceneRunState {
 public:
  explicit SceneRunState(const kerf::v1::Scene& scene)
      : built_(build_wire_saw_scene(wire_saw_spec(scene))),
        fracture_(built_.fracture),
        world_(std::move(built_.bodies), built_.options, std::move(built_.modules), std::move(built_.observers)),
        length_(scene.window().length_um() * 1e-6) {}

  World& world() { return world_; }
  const WireSawScene& built() const { return built_; }
  const FractureModule* fracture() const { return fracture_; }
  long long events() const { return fracture_ ? static_cast<long long>(fracture_->events().size()) : 0; }

  // The mean surface position: where the blocks' tops were, lowered by what fracture removed
  // (exactly the area cut out, spread over the window).
  double surface_position() const {
    return built_.surface_top - (fracture_ ? fracture_->removed_area() / length_ : 0.0);
  }
  std::vector<ConvexPolygon> surface() const {
    std::vector<ConvexPolygon> pieces;
    for (int s = built_.first_surface; s < built_.first_surface + built_.surface_count; ++s) {
      if (world_.active(s)) pieces.push_back(world_.polygon(s));
    }
    return pieces;
  }
  std::vector<ConvexPolygon> grains() const {
    std::vector<ConvexPolygon> out;
    for (int g = built_.first_grain; g < built_.first_grain + built_.grain_count; ++g) out.push_back(world_.polygon(g));
    return out;
  }
  RunSnapshot snapshot() const {
    return {world_.time(), surface(), grains(), world_.polygon(built_.wire), length_};
  }

 private:
  WireSawScene built_;
  const FractureModule* fracture_;
  World world_;
  double length_;
};

// A removal rate, its standard error (0: not available) and its relative error (< 0: not
// available), as the result and the progress report them.
struct RateReport {
  double rate_m_per_s = 0.0;
  double standard_error_m_per_s = 0.0;
  double relative_error = -1.0;
};

RateReport batch_means_report(const RemovalRateEstimate& e) {
  RateReport r;
  // No full batch yet (a run that ended within or just after its warm-up): no rate measured,
  // reported as 0 with no error (the warnings say why).
  r.rate_m_per_s = std::isfinite(e.rate_m_per_s) ? e.rate_m_per_s : 0.0;
  r.standard_error_m_per_s = e.has_error() ? e.standard_error_m_per_s : 0.0;
  r.relative_error = e.has_error() && e.rate_m_per_s > 0.0 ? e.relative_error : -1.0;
  return r;
}

RateReport event_log_report(const EventLogEstimate& e) {
  RateReport r;
  r.rate_m_per_s = e.rate_m_per_s;
  r.standard_error_m_per_s = e.has_error() ? e.standard_error_m_per_s : 0.0;
  r.relative_error = e.has_error() && e.rate_m_per_s > 0.0 ? e.relative_error : -1.0;
  return r;
}

// The run record (RunControl::record_path): the scene, a time series and snapshots at the
// scene's snapshot interval, every removal event, checkpoints, the result.
class RecordWriter {
 public:
  RecordWriter(const std::string& path, const kerf::v1::Scene& scene)
      : record_(path), scene_json_(canonical_json(scene)), snapshot_every_(scene.output().snapshot_interval_s()) {
    record_.set_scene(scene_json_);
  }

  bool due(double t) const { return snapshot_every_ > 0.0 && t >= next_snapshot_; }

  // The time series and snapshots of the run this one resumes, before the checkpoint: written
  // first, and the schedule taken up after the last of them. A sample the stopped run forced
  // at its end (off the schedule) lies at the checkpoint and is not carried, so the record
  // reads as the run's would have, had it never stopped.
  // Samples and snapshots are taken together; a snapshot past the last sample (written at
  // once, where samples are buffered, by a record killed while open) is left to be taken again.
  void carry(const RecordedHistory& history) {
    if (history.samples.empty()) return;
    for (const TimeSample& s : history.samples) record_.add_sample(s);
    last_sample_ = history.samples.back().t;
    for (const RecordedSnapshot& s : history.snapshots) {
      if (s.t <= last_sample_) record_.add_snapshot(s.t, s.surface, s.grains, s.wire);
    }
    advance_schedule_past(last_sample_);
  }

  void write(SceneRunState& run, const RateReport& rate, bool force) {
    World& world = run.world();
    if (const FractureModule* fracture = run.fracture()) {
      for (; recorded_events_ < fracture->events().size(); ++recorded_events_) {
        const RemovalEvent& ev = fracture->events()[recorded_events_];
        record_.add_event({ev.time, ev.x, ev.normal_force, ev.lateral_length, ev.lateral_depth, ev.median_depth,
                           ev.removed_area, ev.grain});
      }
    }
    if (!force && !due(world.time())) return;
    if (world.time() <= last_sample_) return;
    last_sample_ = world.time();
    advance_schedule_past(last_sample_);
    const EnergyLedger e = world.energy();
    record_.add_sample({world.time(), world.steps(), run.surface_position(), rate.rate_m_per_s,
                        rate.standard_error_m_per_s, e.kinetic, e.relative_residual(),
                        world.position(run.built().wire).y, run.events()});
    const std::vector<ConvexPolygon> grains = run.grains();
    const std::vector<ConvexPolygon> surface = run.surface();
    record_.add_snapshot(world.time(), rings_of(surface), rings_of(grains), ring_of(world.polygon(run.built().wire)));
  }

  // A checkpoint while running goes to the side file (run/checkpoint_file.h); the record is
  // flushed, so that what it has so far is on disk too.
  void checkpoint(SceneRunState& run, const RunMeasures& measures, const RateReport& rate) {
    write(run, rate, false);
    write_checkpoint_file(record_.path(), scene_json_, encode_run_checkpoint(run.world(), measures), run.world().time());
    wrote_side_file_ = true;
    record_.flush();
  }

  // After the record was closed with its own checkpoint: the side file is superseded.
  void remove_side_file() {
    if (wrote_side_file_) std::filesystem::remove(checkpoint_file_path(record_.path()));
  }

  RunRecorder& recorder() { return record_; }

 private:
  // The next sample is at the first multiple of the interval after t (summed one interval at a
  // time, as it always was). Past t, not just one interval on: a run resumed at t would
  // otherwise sample every step until the sum caught up with it.
  void advance_schedule_past(double t) {
    if (snapshot_every_ <= 0.0) return;
    do {
      next_snapshot_ += snapshot_every_;
    } while (next_snapshot_ <= t);
  }

  RunRecorder record_;
  std::string scene_json_;
  bool wrote_side_file_ = false;
  double snapshot_every_;
  double next_snapshot_ = 0.0;
  double last_sample_ = -1.0;
  size_t recorded_events_ = 0;
};

// Rz counts craters, not a stationary roughness, until the removed depth is this many times
// the mean crater depth hc (docs/model.md section 7.3).
constexpr double kStationaryRoughnessCraterDepths = 3.0;

void fill_result(RunResult& out, SceneRunState& run, const RunMeasures& measures, double warmup_s,
                 const EventLogEstimate& events, const kerf::v1::Scene& scene) {
  World& world = run.world();
  const WireSawScene& built = run.built();
  const EnergyLedger e = world.energy();
  out.warmup_s = warmup_s;
  const RemovalRateEstimate batch_means = measures.rate.batch_means();
  const RateReport batches = batch_means_report(batch_means);
  out.removal_rate_batch_means_m_per_s = batches.rate_m_per_s;
  out.removal_rate_batch_means_stderr_m_per_s = batches.standard_error_m_per_s;
  out.removal_rate_batches = batch_means.effective_batches;
  out.removal_rate_event_log_m_per_s = events.rate_m_per_s;
  out.removal_rate_event_log_stderr_m_per_s = event_log_report(events).standard_error_m_per_s;
  out.removal_cascades = events.cascades;
  const RateReport chosen = scene.run().rate_estimator() == kerf::v1::Run::RateEstimator::batch_means ? batches : event_log_report(events);
  out.removal_rate_m_per_s = chosen.rate_m_per_s;
  out.removal_rate_stderr_m_per_s = chosen.standard_error_m_per_s;
  out.removal_rate_relative_error = chosen.relative_error;
  const std::vector<ConvexPolygon> surface = run.surface();
  out.rz_m = roughness_rz(surface_profile(surface, built.options.window, built.surface_top - built.block_height));
  out.preston_m2_per_n = out.removal_rate_m_per_s / (scene.wire().pressure_pa() * scene.wire().speed_m_per_s());
  out.sim_time_s = world.time();
  out.steps = world.steps();
  out.removal_events = run.events();
  out.state_digest = hex64(world.state_digest());
  out.dt_s = world.dt();
  out.time_step_reason = world.time_step_choice().reason;
  out.energy_relative_residual = e.relative_residual();
  out.max_overlap_fraction = world.max_overlap_fraction();
  if (const FractureModule* fracture = run.fracture()) {
    double crater_depth_mean = 0.0;
    for (const RemovalEvent& ev : fracture->events()) {
      out.median_crack_depth_max_m = std::max(out.median_crack_depth_max_m, ev.median_depth);
      out.median_crack_depth_mean_m += ev.median_depth / static_cast<double>(out.removal_events);
      crater_depth_mean += ev.lateral_depth / static_cast<double>(out.removal_events);
    }
    out.peak_surface_force_n = fracture->peak_normal_force();
    out.removed_depth_m = fracture->removed_area() / (scene.window().length_um() * 1e-6);
    out.rz_stationary = out.removal_events > 0 &&
                        out.removed_depth_m >= kStationaryRoughnessCraterDepths * crater_depth_mean;
  }
  out.integrator_max_position_correction = world.max_step_error().max_position_correction;
  out.integrator_max_velocity_correction = world.max_step_error().max_velocity_correction;
  out.scene = scene;
  out.grain_count = built.grain_count;
  out.surface_blocks = built.surface_blocks;
}

}  // namespace

RunResult run_scene_or_start_over(const kerf::v1::Scene& resolved, RunControl& control) {
  try {
    return run_scene(resolved, control);
  } catch (const std::invalid_argument&) {
    if (control.resume_from.empty()) throw;
    control.resume_from.clear();
    control.resume_record.clear();
    return run_scene(resolved, control);
  }
}

RunResult run_scene(const kerf::v1::Scene& scene, const RunControl& control) {
  SceneRunState run(scene);
  World& world = run.world();
  RunMeasures measures;
  const long long sample_every = 16;  // steps between samples of the surface position
  if (!control.resume_from.empty()) restore_run_checkpoint(control.resume_from, world, measures);
  // The rates are measured from the end of the warm-up on (measure/warmup.h).
  const bool warmup_fixed = scene.run().warmup() == kerf::v1::Run::Warmup::fixed;
  const double warmup_fixed_s = scene.run().warmup_s();
  const int wire = run.built().wire;
  auto warmed_up = [&] { return warmup_fixed ? world.time() >= warmup_fixed_s : measures.warmup.done(); };
  auto follow_warmup = [&] {
    bool touches = false;
    if (measures.warmup.phase() == WarmupDetector::Phase::kPlaced) {
      world.for_each_contact([&](int i, int j, double, double, Vec2, Vec2) { touches = touches || i == wire || j == wire; });
    }
    measures.warmup.update(world.time(), touches, world.velocity(wire).y);
  };

  auto warmup_end = [&] {
    return warmup_fixed ? warmup_fixed_s : measures.warmup.done() ? measures.warmup.end_s() : world.time();
  };
  // The event log's sums, fed from the end of the warm-up on (rebuilt from the events, which
  // a checkpoint keeps, on a resume).
  EventLogTally tally;
  const double window_m = scene.window().length_um() * 1e-6;
  auto event_log_now = [&]() -> EventLogEstimate {
    if (!warmed_up() || !run.fracture()) return {};
    tally.take_new(run.fracture()->events(), warmup_end());
    return tally.estimate(warmup_end(), world.time(), window_m);
  };
  const bool batch_means_chosen = scene.run().rate_estimator() == kerf::v1::Run::RateEstimator::batch_means;
  // The rate run.rate_estimator reports (docs/model.md section 7.1).
  auto rate_now = [&]() -> RateReport {
    return batch_means_chosen ? batch_means_report(measures.rate.batch_means()) : event_log_report(event_log_now());
  };

  std::vector<std::string> warnings;
  // Read before the new record is created: it may be the same file.
  std::optional<RecordedHistory> carried;
  if (!control.record_path.empty() && !control.resume_from.empty() && !control.resume_record.empty()) {
    try {
      carried = read_recorded_history(control.resume_record, world.time());
    } catch (const std::runtime_error& e) {
      warnings.push_back(std::string(e.what()) + ": this record starts at the checkpoint, t = " +
                         format_number(world.time()) + " s");
    }
  }
  std::unique_ptr<RecordWriter> record;
  if (!control.record_path.empty()) {
    record = std::make_unique<RecordWriter>(control.record_path, scene);
    if (carried) record->carry(*carried);
    record->write(run, rate_now(), false);
  }

  const double t_end = scene.run().sim_time_s();
  const double wall_limit = scene.run().wall_time_limit_s();
  const double progress_every = scene.output().progress_interval_s();
  const double target = scene.run().target_rel_error();
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;
  auto last_checkpoint = start;
  double next_live_snapshot = world.time();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  auto progress = [&] {
    const EnergyLedger e = world.energy();
    const RateReport r = rate_now();
    return RunProgress{world.time(),     t_end,          world.steps(),
                       run.events(),     r.rate_m_per_s, r.standard_error_m_per_s,
                       e.relative_residual(), world.max_step_error().max_position_correction, wall()};
  };
  const bool live_snapshots = control.on_snapshot && control.snapshot_interval_s > 0.0;
  if (live_snapshots) {
    control.on_snapshot(run.snapshot());
    next_live_snapshot += control.snapshot_interval_s;
  }

  RunResult result;
  result.stop_reason = "sim_time";
  try {
    while (world.time() < t_end) {
      world.step();
      if (!warmup_fixed && !measures.warmup.done()) follow_warmup();
      if (world.steps() % sample_every == 0 && warmed_up()) measures.rate.add(world.time(), run.surface_position());
      if (record && record->due(world.time())) record->write(run, rate_now(), false);
      if (live_snapshots && world.time() >= next_live_snapshot) {
        control.on_snapshot(run.snapshot());
        next_live_snapshot += control.snapshot_interval_s;
      }
      if ((world.steps() & 255) != 0) continue;  // clocks and the stop flag every 256 steps
      if (control.stop && control.stop->load(std::memory_order_relaxed)) {
        result.stop_reason = "interrupted";
        break;
      }
      if (control.max_steps > 0 && world.steps() >= control.max_steps) {
        result.stop_reason = "step_limit";
        result.error = "stopped after " + std::to_string(world.steps()) + " steps at t = " +
                       format_number(world.time()) + " s, this server's limit of steps a job";
        break;
      }
      const auto now = std::chrono::steady_clock::now();
      if (wall_limit > 0.0 && wall() >= wall_limit) {
        result.stop_reason = "wall_time_limit";
        break;
      }
      if (record && control.checkpoint_interval_wall_s > 0.0 &&
          std::chrono::duration<double>(now - last_checkpoint).count() >= control.checkpoint_interval_wall_s) {
        last_checkpoint = now;
        record->checkpoint(run, measures, rate_now());
      }
      if (std::chrono::duration<double>(now - last_progress).count() >= progress_every) {
        last_progress = now;
        const RunProgress p = progress();
        if (control.on_progress) control.on_progress(p);
        if (target > 0.0 && p.removal_rate_stderr_m_per_s > 0.0 && p.removal_rate_m_per_s > 0.0 &&
            p.removal_rate_stderr_m_per_s / p.removal_rate_m_per_s <= target) {
          result.stop_reason = "target_rel_error";
          break;
        }
      }
    }
  } catch (const SimulationError& e) {
    result.stop_reason = "unstable";
    result.error = e.what();
  }
  if (control.on_progress) control.on_progress(progress());

  result.wall_s = wall();
  fill_result(result, run, measures, warmup_end(), event_log_now(), scene);
  if (!warmed_up()) {
    warnings.push_back("the run ended within its warm-up (t = " + format_number(world.time()) +
                       " s): the wire had not landed and settled, so no removal rate was measured");
  }
  if (run.fracture() && !result.rz_stationary) {
    warnings.push_back("Rz is not stationary yet: the removed depth " + format_number(result.removed_depth_m) +
                       " m is below " + format_number(kStationaryRoughnessCraterDepths) +
                       " crater depths hc, so Rz still counts single craters");
  }
  result.warnings.insert(result.warnings.end(), warnings.begin(), warnings.end());
  if (record) {
    record->write(run, rate_now(), true);  // a last sample and snapshot of the final state
    RunRecorder& r = record->recorder();
    r.set_result("removal_rate_m_per_s", result.removal_rate_m_per_s);
    r.set_result("removal_rate_stderr_m_per_s", result.removal_rate_stderr_m_per_s);
    r.set_result("removal_rate_batch_means_m_per_s", result.removal_rate_batch_means_m_per_s);
    r.set_result("removal_rate_batch_means_stderr_m_per_s", result.removal_rate_batch_means_stderr_m_per_s);
    r.set_result("removal_rate_event_log_m_per_s", result.removal_rate_event_log_m_per_s);
    r.set_result("removal_rate_event_log_stderr_m_per_s", result.removal_rate_event_log_stderr_m_per_s);
    r.set_result("removal_cascades", static_cast<std::int64_t>(result.removal_cascades));
    r.set_result("rz_m", result.rz_m);
    r.set_result("preston_m2_per_n", result.preston_m2_per_n);
    r.set_result("sim_time_s", result.sim_time_s);
    r.set_result("steps", static_cast<std::int64_t>(result.steps));
    r.set_result("wall_s", result.wall_s);
    r.set_result("removal_events", static_cast<std::int64_t>(result.removal_events));
    r.set_result("state_digest", result.state_digest);
    r.set_result("stop_reason", result.stop_reason);
    r.set_result("energy_relative_residual", result.energy_relative_residual);
    r.set_result("warmup_s", result.warmup_s);
    r.set_result("rz_stationary", static_cast<std::int64_t>(result.rz_stationary ? 1 : 0));
    if (result.stop_reason != "unstable") {
      r.set_checkpoint(encode_run_checkpoint(world, measures), world.time());
    }
    r.close();
    record->remove_side_file();
  }
  return result;
}

}  // namespace kerf
