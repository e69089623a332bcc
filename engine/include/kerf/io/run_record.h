// The record of one run: a single HDF5 file holding the resolved scene, the time series, the
// removal events, snapshots of the geometry and the result. RunRecorder takes plain data (no
// World), so it is testable alone; HDF5 stays inside run_record.cpp, and this header, like
// kerf_engine, does not depend on it.
//
// File layout (every number in SI units, named in the field where it has one):
//
//   /                                 attributes: format = "kerf-run" (string),
//   |                                             format_version = 1 (int64)
//   |-- scene                         string dataset (scalar, UTF-8): the resolved scene as
//   |                                 canonical JSON (spec/canonical_json.h)
//   |-- time_series/                  one row per sample, all of the same length n
//   |   |-- t                         float64 [n]  simulated time, s
//   |   |-- steps                     int64   [n]  time steps taken
//   |   |-- surface_position_m        float64 [n]  mean surface position y_s, m
//   |   |-- removal_rate_m_per_s      float64 [n]  removal rate so far, m/s
//   |   |-- removal_rate_stderr_m_per_s float64 [n] its standard error, m/s
//   |   |-- kinetic_j                 float64 [n]  kinetic energy, J
//   |   |-- energy_residual           float64 [n]  relative energy residual (dimensionless)
//   |   |-- wire_y_m                  float64 [n]  the wire's height, m
//   |   `-- events                    int64   [n]  removal events so far
//   |-- events/                       one row per removal event, all of the same length e
//   |   |-- t                         float64 [e]  s
//   |   |-- x_m                       float64 [e]  where, m
//   |   |-- normal_force_n            float64 [e]  the normal force that triggered it, N
//   |   |-- lateral_length_m          float64 [e]  lateral crack length, m
//   |   |-- lateral_depth_m           float64 [e]  lateral crack depth, m
//   |   |-- median_depth_m            float64 [e]  median crack depth, m
//   |   |-- removed_area_m2           float64 [e]  area removed from the surface, m^2
//   |   `-- grain                     int64   [e]  index of the grain that caused it
//   |-- snapshots/                    attribute count (int64); groups in creation order
//   |   |-- 0/                        attribute t (float64, s)
//   |   |   |-- surface_vertices      float64 [N, 2]  x, y of every surface polygon's
//   |   |   |                         vertices, polygon after polygon, m
//   |   |   |-- surface_offsets       int64 [P + 1]  start row of each polygon in
//   |   |   |                         surface_vertices, then N: polygon i is rows
//   |   |   |                         offsets[i] .. offsets[i + 1] - 1
//   |   |   |-- grain_vertices        float64 [G, 2]  the same for the grains
//   |   |   |-- grain_offsets         int64 [Q + 1]
//   |   |   `-- wire_vertices         float64 [W, 2]  the wire's one polygon
//   |   `-- 1/ ...                    numbered 0, 1, 2, ... in the order they were added
//   `-- result/                       attributes only, one per key: float64, int64 or string
//
// Every time_series and events dataset carries a string attribute `unit` ("s", "m", "m/s",
// "J", "1", "m^2", "N"). They are extendible 1D datasets, chunked by 1024 rows and
// deflate-compressed; rows are buffered in memory and written 1024 at a time and at flush()
// and close(), so a file read while a run is still going holds whole chunks only. Snapshot
// datasets are written at once, uncompressed. Strings are variable-length UTF-8 (h5py reads
// the scene as bytes: f["scene"][()].decode() or f["scene"].asstr()[()]).
//
// Errors: every HDF5 failure is thrown as std::runtime_error naming the file; calling anything
// but close() after close() throws std::logic_error. A recorder is not shareable between threads.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kerf/geometry/polygon.h"

namespace kerf {

// A polygon as the file stores it: its vertices (x, y) in m, in order.
using Ring = std::vector<std::array<double, 2>>;

// The vertices of a ConvexPolygon as a Ring.
Ring ring_of(const ConvexPolygon& polygon);
std::vector<Ring> rings_of(std::span<const ConvexPolygon> polygons);

struct TimeSample {
  double t = 0.0;                            // s
  std::int64_t steps = 0;
  double surface_position_m = 0.0;
  double removal_rate_m_per_s = 0.0;
  double removal_rate_stderr_m_per_s = 0.0;
  double kinetic_j = 0.0;
  double energy_residual = 0.0;              // relative
  double wire_y_m = 0.0;
  std::int64_t events = 0;                   // removal events so far
};

struct EventRow {
  double t = 0.0;  // s
  double x_m = 0.0;
  double normal_force_n = 0.0;
  double lateral_length_m = 0.0;
  double lateral_depth_m = 0.0;
  double median_depth_m = 0.0;
  double removed_area_m2 = 0.0;
  std::int64_t grain = -1;
};

// What a record holds to resume a run: its scene and its last checkpoint. Throws
// std::runtime_error naming the file if either is missing.
struct RecordedCheckpoint {
  std::string scene;                // canonical JSON
  std::vector<std::uint8_t> bytes;  // as given to set_checkpoint
  double t = 0.0;
};
RecordedCheckpoint read_recorded_checkpoint(const std::string& path);

// What a record holds of a run before a time: its time series and snapshots, so that the
// record of a run resumed from a checkpoint at that time can carry them and read as one run.
// (Removal events need no carrying: the checkpoint holds them.) Throws std::runtime_error
// naming the file when it cannot be read, as a record killed while open may not be.
struct RecordedSnapshot {
  double t = 0.0;
  std::vector<Ring> surface, grains;
  Ring wire;
};
struct RecordedHistory {
  std::vector<TimeSample> samples;           // t < before_t, in order
  std::vector<RecordedSnapshot> snapshots;   // likewise
};
RecordedHistory read_recorded_history(const std::string& path, double before_t);

// One snapshot of a record, without reading the others (a long run holds thousands): number
// `index` (0 the first; negative from the end, -1 the last), with its number from the start
// and the record's count; no snapshot for a number the record does not hold. Throws
// std::runtime_error naming the file when it cannot be read.
struct RecordedSnapshotAt {
  std::optional<RecordedSnapshot> snapshot;
  std::int64_t index = 0;
  std::int64_t count = 0;
};
RecordedSnapshotAt read_recorded_snapshot(const std::string& path, std::int64_t index);

// A record's time series thinned for a plot: at most `max_rows` rows (at least 2), every
// `stride`-th row from the first and always the last, so that a curve starts and ends where the
// run did; `count` is the record's own number of rows. Throws std::invalid_argument for
// max_rows < 2 and std::runtime_error naming the file when it cannot be read.
struct RecordedTimeSeries {
  std::vector<TimeSample> samples;
  std::int64_t count = 0;
  std::int64_t stride = 1;
};
RecordedTimeSeries read_recorded_time_series(const std::string& path, std::int64_t max_rows);

class RunRecorder {
 public:
  // Rows buffered per table before they are written (and the chunk size of the datasets).
  static constexpr std::size_t kRowsPerChunk = 1024;

  // Creates (or truncates) the file at `path`; throws std::runtime_error naming the path.
  explicit RunRecorder(std::string path);
  ~RunRecorder();  // close(), swallowing any error
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;
  RunRecorder(RunRecorder&&) noexcept;
  RunRecorder& operator=(RunRecorder&&) noexcept;

  const std::string& path() const { return path_; }

  // /scene; a second call replaces the first.
  void set_scene(std::string_view canonical_json);
  // /checkpoint: the state to resume from (opaque bytes of this build), replaced if set again.
  void set_checkpoint(std::span<const std::uint8_t> bytes, double t);
  void add_sample(const TimeSample& sample);
  void add_event(const EventRow& event);
  // /snapshots/<k>, k = 0, 1, ... in call order.
  void add_snapshot(double t, std::span<const Ring> surface, std::span<const Ring> grains,
                    const Ring& wire);
  // /result attribute `key`; setting a key again replaces it (its type too).
  void set_result(const std::string& key, double value);
  void set_result(const std::string& key, std::int64_t value);
  void set_result(const std::string& key, int value) { set_result(key, std::int64_t{value}); }
  void set_result(const std::string& key, std::string_view value);
  void set_result(const std::string& key, const char* value) {
    set_result(key, std::string_view(value));
  }

  // Writes the buffered rows and asks HDF5 to flush the file to disk.
  void flush();
  // Writes the buffered rows and closes the file. Idempotent.
  void close();
  bool is_open() const { return impl_ != nullptr; }

  std::int64_t samples() const { return samples_; }
  std::int64_t events() const { return events_; }
  std::int64_t snapshots() const { return snapshots_; }

 private:
  struct Impl;
  Impl& open_impl(const char* what);

  std::string path_;
  std::unique_ptr<Impl> impl_;
  std::int64_t samples_ = 0;
  std::int64_t events_ = 0;
  std::int64_t snapshots_ = 0;
};

}  // namespace kerf
