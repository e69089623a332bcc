// `kerf-sim run SCENE.json [--set key=value]... [--out run.h5] [--json]`: one scene, no server.
// Progress goes to stderr (simulated time, steps, the removal-rate estimate, the energy
// residual); the result goes to stdout (a summary, or one JSON object with --json). Ctrl-C
// stops the run cleanly after the current step and reports what it has. The loop itself is
// run/scene_run.h, shared with the server's workers.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "kerf/io/run_record.h"
#include "kerf/json/message_json.h"
#include "kerf/run/checkpoint_file.h"
#include "kerf/run/run_messages.h"
#include "kerf/run/scene_run.h"
#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_error.h"
#include "kerf/spec/scene_file.h"
#include "kerf/util/checked_command_line.h"

namespace kerf::cli {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted = true; }

struct Options {
  std::string scene_path;
  std::string resume;  // a run record to go on from
  std::vector<std::string> overrides;
  std::string out;
  double checkpoint_interval_s = 60.0;  // wall time between checkpoints in the record
  bool json = false;
};

int usage(const char* problem) {
  std::fprintf(stderr, "kerf-sim run: %s\n(kerf-sim run --help lists the options)\n", problem);
  return 2;
}

void print_progress(const RunProgress& p) {
  std::fprintf(stderr, "\r[%5.1f%%] t = %.4g / %.4g s  steps %lld  events %lld  removal rate %.3g +- %.2g m/s  residual %.2g ",
               100.0 * p.sim_time_s / p.target_sim_time_s, p.sim_time_s, p.target_sim_time_s, p.steps,
               p.removal_events, p.removal_rate_m_per_s, p.removal_rate_stderr_m_per_s, p.energy_relative_residual);
}

void print_summary(const RunResult& r) {
  std::printf("simulated %.4g s in %lld steps (%.3g s wall, stopped: %s)\n", r.sim_time_s, r.steps, r.wall_s,
              r.stop_reason.c_str());
  std::printf("removal rate %.4g +- %.2g m/s, Rz %.4g m, Preston %.4g m^2/N, removal events %lld\n",
              r.removal_rate_m_per_s, r.removal_rate_stderr_m_per_s, r.rz_m, r.preston_m2_per_n, r.removal_events);
  std::printf("median crack depth (subsurface damage): mean %.3g m, deepest %.3g m; peak surface force %.3g N\n",
              r.median_crack_depth_mean_m, r.median_crack_depth_max_m, r.peak_surface_force_n);
  std::printf("energy residual %.3g, largest overlap %.3g of a body, state %s\n", r.energy_relative_residual,
              r.max_overlap_fraction, r.state_digest.c_str());
  if (!r.error.empty()) std::printf("error: %s\n", r.error.c_str());
}

}  // namespace

int run_scene(int argc, char** argv) {
  Options o;
  CLI::App app("kerf-sim run: one scene, no server. Progress goes to stderr, the result to stdout (a summary, or "
               "one JSON object with --json); Ctrl-C stops the run after the current step and reports what it has.",
               "kerf-sim run");
  app.add_option("scene", o.scene_path, "the scene file (JSON; engine/scenes/ holds examples)")->type_name("SCENE.json");
  app.add_option("--set", o.overrides, "a scene key's value, e.g. --set wire.speed_m_per_s=20 (repeat for more)")
      ->type_name("KEY=VALUE")
      ->take_all()
      ->allow_extra_args(false);
  app.add_flag("--json", o.json, "print the result as one JSON object");
  const std::vector<CheckedOption> checked = {
      {"--out", "RUN.h5", "write the run record (HDF5) there", "a file name",
       [&](const std::string& v) { o.out = v; return !v.empty(); }},
      {"--checkpoint-interval", "SECONDS", "wall time between checkpoints in the record (0: at the end only; default 60)",
       "seconds >= 0",
       [&](const std::string& v) { return parse_number_text(v, o.checkpoint_interval_s) && o.checkpoint_interval_s >= 0.0; }},
      {"--resume", "RECORD.h5", "go on from a record's last checkpoint (only run.* and output.* may be --set)",
       "a run record", [&](const std::string& v) { o.resume = v; return !v.empty(); }},
  };
  // argv - 1 is the verb, which CLI11 takes for the program's name.
  if (const int code = parse_checked(app, checked, argc + 1, argv - 1, "kerf-sim run"); code >= 0) return code;
  if (o.scene_path.empty() == o.resume.empty()) return usage("give a scene file or --resume RECORD.h5, not both");

  kerf::v1::Scene scene;
  RunControl control;
  try {
    kerf::v1::Scene given;
    if (o.resume.empty()) {
      given = load_scene_file(o.scene_path);
    } else {
      // The physics comes from the record; only when to stop and what to write may change.
      RecordedCheckpoint resumed = read_latest_checkpoint(o.resume);
      given = parse_scene_json(resumed.scene, o.resume);
      control.resume_from = std::move(resumed.bytes);
      control.resume_record = o.resume;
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

  control.record_path = o.out;
  control.checkpoint_interval_wall_s = o.checkpoint_interval_s;
  control.stop = &g_interrupted;
  control.on_progress = print_progress;
  std::signal(SIGINT, on_interrupt);
  RunResult result;
  try {
    result = run_scene(scene, control);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "kerf-sim run: --resume %s: %s\n", o.resume.c_str(), e.what());
    return 2;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "kerf-sim run: --out: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, SIG_DFL);
  std::fprintf(stderr, "\n");
  if (o.json) {
    std::printf("%s\n", message_json_text(to_message(result)).c_str());
  } else {
    std::fprintf(stderr, "kerf-sim run: %d grains, %d surface blocks; %s\n", result.grain_count,
                 result.surface_blocks, result.time_step_reason.c_str());
    print_summary(result);
  }
  return result.stop_reason == "unstable" ? 1 : 0;
}

}  // namespace kerf::cli
