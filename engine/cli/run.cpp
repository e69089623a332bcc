// `kerf-sim run SCENE.json [--set key=value]... [--out run.h5] [--json]`: one scene, no server.
// Progress goes to stderr (simulated time, steps, the removal-rate estimate, the energy
// residual); the result goes to stdout (a summary, or one JSON object with --json). Ctrl-C
// stops the run cleanly after the current step and reports what it has.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstring>
#include <type_traits>
#include <memory>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "io/run_record.h"
#include "world/checkpoint_codec.h"
#include "measure/removal_rate.h"
#include "measure/roughness.h"
#include "scene_spec/canonical_json.h"
#include "scene_spec/scene_defaults.h"
#include "scene_spec/scene_error.h"
#include "scene_spec/scene_file.h"
#include "scene_spec/scene_to_world.h"
#include "util/format.h"

namespace kerf::cli {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted = true; }

std::string hex64(uint64_t x) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(x));
  return buffer;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}

struct Options {
  std::string scene_path;
  std::string resume;  // a run record to go on from
  std::vector<std::string> overrides;
  std::string out;
  bool json = false;
};

// What a run's record keeps to resume it: the world's checkpoint and the removal-rate
// estimator (so that the resumed run's rate equals the uninterrupted run's).
std::vector<uint8_t> run_checkpoint(const World& world, const RemovalRateEstimator& rate) {
  static_assert(std::is_trivially_copyable_v<RemovalRateEstimator>);
  const std::vector<uint8_t> state = encode_checkpoint(world.checkpoint());
  const uint64_t world_size = state.size();
  // [size of the world's bytes][the world's bytes][the estimator], by memcpy into one buffer.
  std::vector<uint8_t> out(sizeof world_size + state.size() + sizeof rate);
  std::memcpy(out.data(), &world_size, sizeof world_size);
  std::memcpy(out.data() + sizeof world_size, state.data(), state.size());
  std::memcpy(out.data() + sizeof world_size + state.size(), static_cast<const void*>(&rate), sizeof rate);
  return out;
}

void restore_run(std::span<const uint8_t> bytes, World& world, RemovalRateEstimator& rate) {
  uint64_t world_size = 0;
  if (bytes.size() < sizeof world_size) throw std::invalid_argument("checkpoint: truncated");
  std::memcpy(&world_size, bytes.data(), sizeof world_size);
  if (bytes.size() != sizeof world_size + world_size + sizeof rate) {
    throw std::invalid_argument("checkpoint: not written by this build of kerf-sim");
  }
  world.restore(decode_checkpoint(bytes.subspan(sizeof world_size, world_size)));
  std::memcpy(static_cast<void*>(&rate), bytes.data() + sizeof world_size + world_size, sizeof rate);
}

int usage(const char* problem) {
  std::fprintf(stderr,
               "kerf-sim run: %s\nusage: kerf-sim run SCENE.json [--set key=value]... [--out run.h5] [--json]\n"
               "       kerf-sim run --resume RECORD.h5 [--set run.*=...] [--out next.h5] [--json]\n",
               problem);
  return 2;
}

}  // namespace

int run_scene(int argc, char** argv) {
  Options o;
  for (int k = 0; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--json") {
      o.json = true;
    } else if (a == "--set" && k + 1 < argc) {
      o.overrides.push_back(argv[++k]);
    } else if (a.rfind("--set=", 0) == 0) {
      o.overrides.push_back(a.substr(6));
    } else if (a == "--out" && k + 1 < argc) {
      o.out = argv[++k];
    } else if (a == "--resume" && k + 1 < argc) {
      o.resume = argv[++k];
    } else if (!a.empty() && a[0] != '-' && o.scene_path.empty()) {
      o.scene_path = a;
    } else {
      return usage(("unknown or incomplete option '" + a + "'").c_str());
    }
  }
  if (o.scene_path.empty() == o.resume.empty()) return usage("give a scene file or --resume RECORD.h5, not both");

  kerf::v1::Scene scene;
  RecordedCheckpoint resumed;
  try {
    kerf::v1::Scene given;
    if (o.resume.empty()) {
      given = load_scene_file(o.scene_path);
    } else {
      // The physics comes from the record; only when to stop and what to write may change.
      resumed = read_recorded_checkpoint(o.resume);
      given = parse_scene_json(resumed.scene, o.resume);
      for (const std::string& set : o.overrides) {
        if (set.rfind("run.", 0) != 0 && set.rfind("output.", 0) != 0) {
          throw SceneError(set, "--resume: only run.* and output.* may change, not '" + set + "'");
        }
      }
    }
    for (const std::string& set : o.overrides) apply_override(given, set);
    scene = resolve_defaults(given);
    validate_scene(scene);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "kerf-sim run: %s\n", e.what());
    return 2;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "kerf-sim run: --resume: %s\n", e.what());
    return 2;
  }

  std::vector<std::string> warnings;
  WireSawScene built = build_wire_saw_scene(wire_saw_spec(scene));
  const FractureModule* fracture = built.fracture;
  World world(std::move(built.bodies), built.options, std::move(built.modules), std::move(built.observers));
  const double length = scene.window().length_um() * 1e-6;
  // The mean surface position: where the blocks' tops were, lowered by what fracture removed
  // (exactly the area cut out, spread over the window).
  auto surface_position = [&] { return built.surface_top - (fracture ? fracture->removed_area() / length : 0.0); };
  RemovalRateEstimator rate_estimator;
  const long long sample_every = 16;
  if (!o.resume.empty()) {
    try {
      restore_run(resumed.bytes, world, rate_estimator);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "kerf-sim run: --resume %s: %s\n", o.resume.c_str(), e.what());
      return 2;
    }
  }

  // The run record (--out): the scene, a time series and snapshots at the snapshot interval,
  // every removal event, the result.
  std::unique_ptr<RunRecorder> record;
  if (!o.out.empty()) {
    try {
      record = std::make_unique<RunRecorder>(o.out);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kerf-sim run: --out: %s\n", e.what());
      return 2;
    }
    record->set_scene(canonical_json(scene));
  }
  const double snapshot_every = scene.output().snapshot_interval_s();
  double next_snapshot = 0.0;
  double last_sample = -1.0;
  size_t recorded_events = 0;
  auto surface_polygons = [&] {
    std::vector<ConvexPolygon> pieces;
    for (int s = built.first_surface; s < built.first_surface + built.surface_count; ++s) {
      if (world.active(s)) pieces.push_back(world.polygon(s));
    }
    return pieces;
  };
  auto write_record = [&] {
    if (!record) return;
    if (fracture) {
      for (; recorded_events < fracture->events().size(); ++recorded_events) {
        const RemovalEvent& ev = fracture->events()[recorded_events];
        record->add_event({ev.time, ev.x, ev.normal_force, ev.lateral_length, ev.lateral_depth, ev.median_depth,
                           ev.removed_area, ev.grain});
      }
    }
    if (snapshot_every <= 0.0 || world.time() < next_snapshot || world.time() <= last_sample) return;
    next_snapshot += snapshot_every;
    last_sample = world.time();
    const RemovalRateEstimate r = rate_estimator.batch_means();
    const EnergyLedger e = world.energy();
    record->add_sample({world.time(), world.steps(), surface_position(), r.rate_m_per_s,
                        r.has_error() ? r.standard_error_m_per_s : 0.0, e.kinetic, e.relative_residual(),
                        world.position(built.wire).y,
                        static_cast<std::int64_t>(fracture ? fracture->events().size() : 0)});
    std::vector<ConvexPolygon> grains;
    for (int g = built.first_grain; g < built.first_grain + built.grain_count; ++g) grains.push_back(world.polygon(g));
    const std::vector<ConvexPolygon> surface = surface_polygons();
    record->add_snapshot(world.time(), rings_of(surface), rings_of(grains), ring_of(world.polygon(built.wire)));
  };
  write_record();
  std::fprintf(stderr, "kerf-sim run: %d grains, %d surface blocks; %s\n", built.grain_count, built.surface_blocks,
               world.time_step_choice().reason.c_str());

  std::signal(SIGINT, on_interrupt);
  const double t_end = scene.run().sim_time_s();
  const double wall_limit = scene.run().wall_time_limit_s();
  const double progress_every = scene.output().progress_interval_s();
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;
  std::string stop_reason = "sim_time";
  std::string error;
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  try {
    while (world.time() < t_end) {
      world.step();
      if (world.steps() % sample_every == 0) rate_estimator.add(world.time(), surface_position());
      if (record && world.time() >= next_snapshot) write_record();
      if ((world.steps() & 255) != 0) continue;  // clocks and signals every 256 steps
      if (g_interrupted) {
        stop_reason = "interrupted";
        break;
      }
      const auto now = std::chrono::steady_clock::now();
      if (wall_limit > 0.0 && wall() >= wall_limit) {
        stop_reason = "wall_time_limit";
        break;
      }
      if (std::chrono::duration<double>(now - last_progress).count() >= progress_every) {
        last_progress = now;
        const EnergyLedger e = world.energy();
        const RemovalRateEstimate r = rate_estimator.batch_means();
        std::fprintf(stderr, "\r[%5.1f%%] t = %.4g / %.4g s  steps %lld  events %zu  removal rate %.3g +- %.2g m/s  residual %.2g ",
                     100.0 * world.time() / t_end, world.time(), t_end, world.steps(),
                     fracture ? fracture->events().size() : size_t{0}, r.rate_m_per_s,
                     r.has_error() ? r.standard_error_m_per_s : 0.0, e.relative_residual());
        const double target = scene.run().target_rel_error();
        if (target > 0.0 && r.has_error() && r.rate_m_per_s > 0.0 && r.relative_error <= target) {
          stop_reason = "target_rel_error";
          break;
        }
      }
    }
  } catch (const SimulationError& e) {
    stop_reason = "unstable";
    error = e.what();
  }
  std::fprintf(stderr, "\n");
  std::signal(SIGINT, SIG_DFL);

  const EnergyLedger e = world.energy();
  const double wall_s = wall();
  const RemovalRateEstimate estimate = rate_estimator.batch_means();
  const double rate = estimate.rate_m_per_s;
  const double rate_error = estimate.has_error() ? estimate.standard_error_m_per_s : 0.0;
  const std::vector<ConvexPolygon> surface = surface_polygons();
  const double rz = roughness_rz(surface_profile(surface, built.options.window, built.surface_top - built.block_height));
  const double preston = rate / (scene.wire().pressure_pa() * scene.wire().speed_m_per_s());
  const size_t events = fracture ? fracture->events().size() : 0;
  double deepest_median_crack = 0.0, mean_median_crack = 0.0;
  if (fracture) {
    for (const RemovalEvent& ev : fracture->events()) {
      deepest_median_crack = std::max(deepest_median_crack, ev.median_depth);
      mean_median_crack += ev.median_depth / static_cast<double>(events);
    }
  }
  if (record) {
    try {
      next_snapshot = world.time();  // a last sample and snapshot of the final state
      write_record();
      record->set_result("removal_rate_m_per_s", rate);
      record->set_result("removal_rate_stderr_m_per_s", rate_error);
      record->set_result("rz_m", rz);
      record->set_result("preston_m2_per_n", preston);
      record->set_result("sim_time_s", world.time());
      record->set_result("steps", static_cast<std::int64_t>(world.steps()));
      record->set_result("wall_s", wall_s);
      record->set_result("removal_events", static_cast<std::int64_t>(events));
      record->set_result("state_digest", hex64(world.state_digest()));
      record->set_result("stop_reason", stop_reason);
      record->set_result("energy_relative_residual", e.relative_residual());
      if (stop_reason != "unstable") record->set_checkpoint(run_checkpoint(world, rate_estimator), world.time());
      record->close();
    } catch (const std::exception& x) {
      std::fprintf(stderr, "kerf-sim run: --out: %s\n", x.what());
      return 2;
    }
  }
  if (o.json) {
    std::printf("{\"removal_rate_m_per_s\": %s, \"removal_rate_stderr_m_per_s\": %s, \"rz_m\": %s, "
                "\"preston_m2_per_n\": %s, \"sim_time_s\": %s, \"steps\": %lld, \"wall_s\": %s, "
                "\"removal_events\": %zu, \"state_digest\": \"%s\", \"dt_s\": %s, \"time_step_reason\": %s, "
                "\"energy_relative_residual\": %s, \"max_overlap_fraction\": %s, \"stop_reason\": \"%s\", "
                "\"error\": %s, \"warnings\": [",
                format_number(rate).c_str(), format_number(rate_error).c_str(), format_number(rz).c_str(),
                format_number(preston).c_str(), format_number(world.time()).c_str(), world.steps(),
                format_number(wall_s).c_str(), events, hex64(world.state_digest()).c_str(), format_number(world.dt()).c_str(),
                json_string(world.time_step_choice().reason).c_str(), format_number(e.relative_residual()).c_str(),
                format_number(world.max_overlap_fraction()).c_str(), stop_reason.c_str(),
                error.empty() ? "null" : json_string(error).c_str());
    for (size_t k = 0; k < warnings.size(); ++k) std::printf("%s%s", k ? ", " : "", json_string(warnings[k]).c_str());
    std::printf("], \"removal_rate_relative_error\": %s, \"removal_rate_batches\": %d, "
                "\"median_crack_depth_mean_m\": %s, \"median_crack_depth_max_m\": %s, "
                "\"peak_surface_force_n\": %s, \"integrator_max_position_correction\": %s, "
                "\"integrator_max_velocity_correction\": %s, \"scene\": %s}\n",
                estimate.has_error() && rate > 0.0 ? format_number(estimate.relative_error).c_str() : "null",
                estimate.effective_batches, format_number(mean_median_crack).c_str(),
                format_number(deepest_median_crack).c_str(),
                format_number(fracture ? fracture->peak_normal_force() : 0.0).c_str(),
                format_number(world.max_step_error().max_position_correction).c_str(),
                format_number(world.max_step_error().max_velocity_correction).c_str(), canonical_json(scene).c_str());
  } else {
    std::printf("simulated %.4g s in %lld steps (%.3g s wall, stopped: %s)\n", world.time(), world.steps(), wall_s,
                stop_reason.c_str());
    std::printf("removal rate %.4g +- %.2g m/s, Rz %.4g m, Preston %.4g m^2/N, removal events %zu\n", rate,
                rate_error, rz, preston, events);
    std::printf("median crack depth (subsurface damage): mean %.3g m, deepest %.3g m; peak surface force %.3g N\n",
                mean_median_crack, deepest_median_crack, fracture ? fracture->peak_normal_force() : 0.0);
    std::printf("energy residual %.3g, largest overlap %.3g of a body, state %s\n", e.relative_residual(),
                world.max_overlap_fraction(), hex64(world.state_digest()).c_str());
    if (!error.empty()) std::printf("error: %s\n", error.c_str());
  }
  return stop_reason == "unstable" ? 1 : 0;
}

}  // namespace kerf::cli
