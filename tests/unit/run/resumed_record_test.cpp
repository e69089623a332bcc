// A run stopped and resumed from its checkpoint: the new record carries the earlier one's time
// series and snapshots, and reads as the record of a run that never stopped, sample for sample.
#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "fresh_record_path.h"
#include "kerf/io/run_record.h"
#include "kerf/run/checkpoint_file.h"
#include "kerf/run/scene_run.h"
#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_file.h"

namespace kerf {
namespace {

constexpr double kSimTime = 1e-5;
constexpr double kSampleInterval = 5e-7;  // output.snapshot_interval_s: 20 samples a run
constexpr double kStopAfter = 4e-6;

std::string fresh_path(const std::string& name) { return fresh_record_path("kerf-resumed-record", name); }

kerf::v1::Scene scene() {
  kerf::v1::Scene s = load_scene_file(std::string(KERF_SCENES_DIR) + "/fluid_only.json");
  s.mutable_run()->set_sim_time_s(kSimTime);
  // A run this short ends before the wire lands: its rates are measured from a fixed warm-up
  // instead, within the run, so that a resume also carries the estimator's start.
  s.mutable_run()->set_warmup(kerf::v1::Run::Warmup::fixed);
  s.mutable_run()->set_warmup_s(0.2 * kSimTime);
  s.mutable_output()->set_snapshot_interval_s(kSampleInterval);
  return resolve_defaults(s);
}

RecordedHistory whole_history(const std::string& path) {
  return read_recorded_history(path, std::numeric_limits<double>::infinity());
}

// A run stopped (at a 256-step boundary) once its simulated time passes kStopAfter.
RunResult stopped_run(const std::string& record) {
  std::atomic<bool> stop{false};
  RunControl control;
  control.record_path = record;
  control.stop = &stop;
  control.snapshot_interval_s = kSampleInterval;
  control.on_snapshot = [&stop](const RunSnapshot& s) {
    if (s.t >= kStopAfter) stop = true;
  };
  return run_scene(scene(), control);
}

RunResult resumed_run(const std::string& from, const std::string& carried_from, const std::string& record) {
  RunControl control;
  control.record_path = record;
  control.resume_from = read_latest_checkpoint(from).bytes;
  control.resume_record = carried_from;
  return run_scene(scene(), control);
}

// Bit for bit: the rate is NaN until the first samples of the surface are in.
std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

void expect_same_samples(const RecordedHistory& a, const RecordedHistory& b) {
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const TimeSample &x = a.samples[i], &y = b.samples[i];
    EXPECT_EQ(bits(x.t), bits(y.t)) << i;
    EXPECT_EQ(x.steps, y.steps) << i;
    EXPECT_EQ(bits(x.surface_position_m), bits(y.surface_position_m)) << i;
    EXPECT_EQ(bits(x.removal_rate_m_per_s), bits(y.removal_rate_m_per_s)) << i;
    EXPECT_EQ(bits(x.removal_rate_stderr_m_per_s), bits(y.removal_rate_stderr_m_per_s)) << i;
    EXPECT_EQ(bits(x.kinetic_j), bits(y.kinetic_j)) << i;
    EXPECT_EQ(bits(x.energy_residual), bits(y.energy_residual)) << i;
    EXPECT_EQ(bits(x.wire_y_m), bits(y.wire_y_m)) << i;
    EXPECT_EQ(x.events, y.events) << i;
  }
}

TEST(ResumedRecord, ReadsAsTheRecordOfARunThatNeverStopped) {
  const std::string whole = fresh_path("whole.h5"), first = fresh_path("first.h5"), second = fresh_path("second.h5");
  RunControl straight;
  straight.record_path = whole;
  const RunResult never_stopped = run_scene(scene(), straight);
  const RunResult stopped = stopped_run(first);
  ASSERT_EQ(stopped.stop_reason, "interrupted");
  ASSERT_LT(stopped.sim_time_s, kSimTime);
  const RunResult resumed = resumed_run(first, first, second);
  EXPECT_EQ(resumed.state_digest, never_stopped.state_digest);
  EXPECT_TRUE(resumed.warnings.empty()) << resumed.warnings.front();

  const RecordedHistory expected = whole_history(whole), got = whole_history(second);
  ASSERT_GE(expected.samples.size(), 20u);
  // The stopped record ends early, with a sample forced at its stop; the resumed one has neither gap nor extra.
  EXPECT_LT(whole_history(first).samples.size(), expected.samples.size());
  expect_same_samples(expected, got);
  ASSERT_EQ(expected.snapshots.size(), got.snapshots.size());
  for (std::size_t k = 0; k < expected.snapshots.size(); ++k) {
    EXPECT_EQ(expected.snapshots[k].t, got.snapshots[k].t) << k;
    EXPECT_EQ(expected.snapshots[k].grains, got.snapshots[k].grains) << k;
    EXPECT_EQ(expected.snapshots[k].surface, got.snapshots[k].surface) << k;
    EXPECT_EQ(expected.snapshots[k].wire, got.snapshots[k].wire) << k;
  }

  // Resumed again, into the file it resumes from: read before it is written over.
  const RunResult in_place = resumed_run(first, first, first);
  EXPECT_EQ(in_place.state_digest, never_stopped.state_digest);
  expect_same_samples(expected, whole_history(first));
}

TEST(ResumedRecord, AnUnreadableEarlierRecordIsAWarningAndTheRecordStartsAtTheCheckpoint) {
  const std::string first = fresh_path("first-b.h5"), broken = fresh_path("broken.h5"), second = fresh_path("second-b.h5");
  stopped_run(first);
  std::ofstream(broken) << "not an HDF5 file";
  const double resumed_at = read_latest_checkpoint(first).t;
  const RunResult resumed = resumed_run(first, broken, second);
  ASSERT_EQ(resumed.warnings.size(), 1u);
  EXPECT_NE(resumed.warnings[0].find(broken), std::string::npos) << resumed.warnings[0];
  EXPECT_NE(resumed.warnings[0].find("starts at the checkpoint"), std::string::npos) << resumed.warnings[0];

  const RecordedHistory got = whole_history(second);
  ASSERT_GE(got.samples.size(), 3u);
  EXPECT_EQ(got.samples.front().t, resumed_at);
  // On the schedule from there: one sample an interval, not one a step until it caught up.
  for (std::size_t i = 1; i + 1 < got.samples.size(); ++i) {
    EXPECT_GT(got.samples[i].t - got.samples[i - 1].t, 0.5 * kSampleInterval) << i;
  }
  const std::size_t after = static_cast<std::size_t>(std::floor((kSimTime - resumed_at) / kSampleInterval));
  EXPECT_LE(got.samples.size(), after + 3);
}

TEST(ResumedRecord, ACheckpointOfAnotherBuildIsDroppedAndTheRunStartsOver) {
  RunControl plain;
  const RunResult fresh = run_scene(scene(), plain);
  RunControl control;
  control.resume_from = {0x6b, 0x65, 0x72, 0x66, 0x00, 0x01};  // not a checkpoint this build reads
  control.resume_record = fresh_path("elsewhere");
  EXPECT_THROW(run_scene(scene(), control), std::invalid_argument);
  const RunResult started_over = run_scene_or_start_over(scene(), control);
  EXPECT_EQ(started_over.state_digest, fresh.state_digest);
  EXPECT_EQ(started_over.sim_time_s, fresh.sim_time_s);
  EXPECT_TRUE(control.resume_from.empty());
  EXPECT_TRUE(control.resume_record.empty());
  // With nothing to resume, the error is the run's own, as run_scene's.
  kerf::v1::Scene broken = scene();
  RunControl unwritable;
  unwritable.record_path = "/nonexistent-dir/kerf/run.h5";
  EXPECT_THROW(run_scene_or_start_over(broken, unwritable), std::runtime_error);
}

}  // namespace
}  // namespace kerf
