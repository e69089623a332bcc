// The run record: written by RunRecorder, read back with HDF5's own C++ API, value for value.
// The known values below are also computed by read_run_record.py (the h5py test): keep the
// two in step.
#include <gtest/gtest.h>

#include <H5Cpp.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "kerf/io/run_record.h"

namespace kerf {
namespace {

constexpr int kSamples = 3000;  // crosses two chunk boundaries (1024, 2048) and ends mid-chunk
constexpr int kEvents = 5;
const std::string kScene = R"({"grains":{"count":40},"seed":1,"wire":{"speed_m_per_s":10}})";

TimeSample sample(int i) {
  TimeSample s;
  s.t = (i + 1) * 1e-9;
  s.steps = 7 * i;
  s.surface_position_m = -1e-6 * i / 3.0;
  s.removal_rate_m_per_s = 1e-3 / (i + 1);
  s.removal_rate_stderr_m_per_s = 1e-5 + i * 1e-9;
  s.kinetic_j = 0.5 * i * i * 1e-12;
  s.energy_residual = (i % 7) * 1e-10 - 3e-10;
  s.wire_y_m = 2e-5 - i * 1e-10;
  s.events = i / 100;
  return s;
}

EventRow event(int j) {
  EventRow e;
  e.t = j * 1e-7 + 1e-8;
  e.x_m = j * 1e-5;
  e.normal_force_n = 0.03 + j * 1e-3;
  e.lateral_length_m = 1e-6 * (j + 1);
  e.lateral_depth_m = 5e-7 * (j + 1);
  e.median_depth_m = 2e-6 * (j + 1);
  e.removed_area_m2 = 1e-12 * (j + 1) * (j + 1);
  e.grain = 3 * j + 1;
  return e;
}

Ring rect(double x0, double x1, double y0, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

const std::vector<Ring> kSurface0 = {rect(0, 25e-6, -25e-6, 0), rect(25e-6, 50e-6, -25e-6, 1e-7)};
const std::vector<Ring> kGrains0 = {{{1e-6, 1e-6}, {3e-6, 1e-6}, {2e-6, 4e-6}},
                                    {{5e-6, 2e-6}, {8e-6, 2e-6}, {8e-6, 5e-6}, {6e-6, 6e-6}, {5e-6, 4e-6}},
                                    {{1e-5, 1e-6}, {1.2e-5, 1.5e-6}, {1.1e-5, 3e-6}}};
const Ring kWire0 = rect(0, 50e-6, 1e-5, 1.3e-5);
const std::vector<Ring> kSurface1 = {rect(0, 50e-6, -25e-6, -1e-7)};
const std::vector<Ring> kGrains1 = {};  // a snapshot may have no grains
const Ring kWire1 = rect(0, 50e-6, 9e-6, 1.2e-5);

// A fresh path in the test's temporary directory, or where KERF_RUN_RECORD_OUT says (the ctest
// fixture that leaves a file for the h5py test).
std::string record_path(const std::string& name, bool* keep = nullptr) {
  if (keep != nullptr) {
    if (const char* out = std::getenv("KERF_RUN_RECORD_OUT"); out != nullptr && *out != '\0') {
      *keep = true;
      return out;
    }
    *keep = false;
  }
  const std::string path = ::testing::TempDir() + "kerf_run_record_" + name + ".h5";
  std::remove(path.c_str());
  return path;
}

void write_known_record(const std::string& path) {
  RunRecorder recorder(path);
  recorder.set_scene(kScene);
  for (int i = 0; i < kSamples; ++i) {
    recorder.add_sample(sample(i));
    if (i == 1000) recorder.add_snapshot(sample(i).t, kSurface0, kGrains0, kWire0);
    if (i == 2500) recorder.add_snapshot(sample(i).t, kSurface1, kGrains1, kWire1);
    if (i % 600 == 599) recorder.add_event(event(i / 600));
  }
  recorder.set_result("removal_rate_m_per_s", 1.25e-9);
  recorder.set_result("steps", std::int64_t{123456789012});
  recorder.set_result("stop_reason", "sim_time");
  recorder.set_result("rz_m", 3.5e-7);
  EXPECT_EQ(recorder.samples(), kSamples);
  EXPECT_EQ(recorder.events(), kEvents);
  EXPECT_EQ(recorder.snapshots(), 2);
  recorder.close();
}

// Readers, with HDF5's C++ API.
std::vector<hsize_t> dims_of(const H5::DataSet& dataset) {
  const H5::DataSpace space = dataset.getSpace();
  std::vector<hsize_t> dims(space.getSimpleExtentNdims());
  space.getSimpleExtentDims(dims.data());
  return dims;
}

template <class T>
std::vector<T> read_all(const H5::H5File& file, const std::string& name, const H5::PredType& type) {
  const H5::DataSet dataset = file.openDataSet(name);
  EXPECT_EQ(dataset.getDataType().getClass(), type.getClass()) << name;
  std::vector<T> values(dataset.getSpace().getSimpleExtentNpoints());
  if (!values.empty()) dataset.read(values.data(), type);
  return values;
}

std::vector<double> read_doubles(const H5::H5File& file, const std::string& name) {
  return read_all<double>(file, name, H5::PredType::NATIVE_DOUBLE);
}

std::vector<std::int64_t> read_ints(const H5::H5File& file, const std::string& name) {
  return read_all<std::int64_t>(file, name, H5::PredType::NATIVE_INT64);
}

std::string read_string_attribute(const H5::H5Object& owner, const std::string& name) {
  const H5::Attribute attribute = owner.openAttribute(name);
  std::string value;
  attribute.read(attribute.getStrType(), value);
  return value;
}

double read_double_attribute(const H5::H5Object& owner, const std::string& name) {
  const H5::Attribute attribute = owner.openAttribute(name);
  EXPECT_EQ(attribute.getTypeClass(), H5T_FLOAT) << name;
  double value = 0;
  attribute.read(H5::PredType::NATIVE_DOUBLE, &value);
  return value;
}

std::int64_t read_int_attribute(const H5::H5Object& owner, const std::string& name) {
  const H5::Attribute attribute = owner.openAttribute(name);
  EXPECT_EQ(attribute.getTypeClass(), H5T_INTEGER) << name;
  std::int64_t value = 0;
  attribute.read(H5::PredType::NATIVE_INT64, &value);
  return value;
}

std::int64_t rows_of(const H5::H5File& file, const std::string& name) {
  return dims_of(file.openDataSet(name)).at(0);
}

// The snapshot's polygons, rebuilt from its vertices and offsets.
std::vector<Ring> read_rings(const H5::H5File& file, const std::string& group, const std::string& kind) {
  const std::string vertices_name = group + "/" + kind + "_vertices";
  const std::vector<hsize_t> dims = dims_of(file.openDataSet(vertices_name));
  EXPECT_EQ(dims.size(), 2u);
  EXPECT_EQ(dims.at(1), 2u);
  const std::vector<double> xy = read_doubles(file, vertices_name);
  const std::vector<std::int64_t> offsets = read_ints(file, group + "/" + kind + "_offsets");
  EXPECT_FALSE(offsets.empty());
  EXPECT_EQ(offsets.front(), 0);
  EXPECT_EQ(offsets.back(), static_cast<std::int64_t>(dims.at(0)));
  std::vector<Ring> rings;
  for (std::size_t p = 0; p + 1 < offsets.size(); ++p) {
    Ring ring;
    for (std::int64_t v = offsets[p]; v < offsets[p + 1]; ++v) ring.push_back({xy[2 * v], xy[2 * v + 1]});
    rings.push_back(ring);
  }
  return rings;
}

Ring read_wire(const H5::H5File& file, const std::string& group) {
  const std::vector<double> xy = read_doubles(file, group + "/wire_vertices");
  Ring ring;
  for (std::size_t v = 0; v + 1 < xy.size(); v += 2) ring.push_back({xy[v], xy[v + 1]});
  return ring;
}

TEST(RunRecord, KnownRecordReadsBackExactly) {
  bool keep = false;
  const std::string path = record_path("known", &keep);
  write_known_record(path);
  // Everything the recorder opened is closed again: the file is really closed. (Not datatypes:
  // HDF5's C++ library keeps ids of its own for the predefined types.)
  for (unsigned type : {H5F_OBJ_FILE, H5F_OBJ_DATASET, H5F_OBJ_GROUP, H5F_OBJ_ATTR})
    EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, type), 0) << type;

  const H5::H5File file(path, H5F_ACC_RDONLY);
  EXPECT_EQ(read_string_attribute(file, "format"), "kerf-run");
  EXPECT_EQ(read_int_attribute(file, "format_version"), 1);

  std::string scene;
  const H5::DataSet scene_dataset = file.openDataSet("scene");
  scene_dataset.read(scene, scene_dataset.getStrType());
  EXPECT_EQ(scene, kScene);

  const auto t = read_doubles(file, "time_series/t");
  const auto steps = read_ints(file, "time_series/steps");
  const auto surface = read_doubles(file, "time_series/surface_position_m");
  const auto rate = read_doubles(file, "time_series/removal_rate_m_per_s");
  const auto stderr_rate = read_doubles(file, "time_series/removal_rate_stderr_m_per_s");
  const auto kinetic = read_doubles(file, "time_series/kinetic_j");
  const auto residual = read_doubles(file, "time_series/energy_residual");
  const auto wire_y = read_doubles(file, "time_series/wire_y_m");
  const auto events_so_far = read_ints(file, "time_series/events");
  for (const auto* column : {&t, &surface, &rate, &stderr_rate, &kinetic, &residual, &wire_y}) {
    ASSERT_EQ(column->size(), static_cast<std::size_t>(kSamples));
  }
  ASSERT_EQ(steps.size(), static_cast<std::size_t>(kSamples));
  ASSERT_EQ(events_so_far.size(), static_cast<std::size_t>(kSamples));
  for (int i = 0; i < kSamples; ++i) {
    const TimeSample s = sample(i);
    ASSERT_EQ(t[i], s.t) << i;
    ASSERT_EQ(steps[i], s.steps) << i;
    ASSERT_EQ(surface[i], s.surface_position_m) << i;
    ASSERT_EQ(rate[i], s.removal_rate_m_per_s) << i;
    ASSERT_EQ(stderr_rate[i], s.removal_rate_stderr_m_per_s) << i;
    ASSERT_EQ(kinetic[i], s.kinetic_j) << i;
    ASSERT_EQ(residual[i], s.energy_residual) << i;
    ASSERT_EQ(wire_y[i], s.wire_y_m) << i;
    ASSERT_EQ(events_so_far[i], s.events) << i;
  }
  EXPECT_EQ(read_string_attribute(file.openDataSet("time_series/t"), "unit"), "s");
  EXPECT_EQ(read_string_attribute(file.openDataSet("time_series/removal_rate_m_per_s"), "unit"), "m/s");

  const auto et = read_doubles(file, "events/t");
  const auto ex = read_doubles(file, "events/x_m");
  const auto force = read_doubles(file, "events/normal_force_n");
  const auto lateral_length = read_doubles(file, "events/lateral_length_m");
  const auto lateral_depth = read_doubles(file, "events/lateral_depth_m");
  const auto median_depth = read_doubles(file, "events/median_depth_m");
  const auto area = read_doubles(file, "events/removed_area_m2");
  const auto grain = read_ints(file, "events/grain");
  ASSERT_EQ(et.size(), static_cast<std::size_t>(kEvents));
  ASSERT_EQ(grain.size(), static_cast<std::size_t>(kEvents));
  for (int j = 0; j < kEvents; ++j) {
    const EventRow e = event(j);
    EXPECT_EQ(et.at(j), e.t) << j;
    EXPECT_EQ(ex.at(j), e.x_m) << j;
    EXPECT_EQ(force.at(j), e.normal_force_n) << j;
    EXPECT_EQ(lateral_length.at(j), e.lateral_length_m) << j;
    EXPECT_EQ(lateral_depth.at(j), e.lateral_depth_m) << j;
    EXPECT_EQ(median_depth.at(j), e.median_depth_m) << j;
    EXPECT_EQ(area.at(j), e.removed_area_m2) << j;
    EXPECT_EQ(grain.at(j), e.grain) << j;
  }
  EXPECT_EQ(read_string_attribute(file.openDataSet("events/removed_area_m2"), "unit"), "m^2");

  const H5::Group snapshots = file.openGroup("snapshots");
  EXPECT_EQ(read_int_attribute(snapshots, "count"), 2);
  EXPECT_EQ(snapshots.getNumObjs(), 2u);
  EXPECT_EQ(read_double_attribute(file.openGroup("snapshots/0"), "t"), sample(1000).t);
  EXPECT_EQ(read_rings(file, "snapshots/0", "surface"), kSurface0);
  EXPECT_EQ(read_rings(file, "snapshots/0", "grain"), kGrains0);
  EXPECT_EQ(read_wire(file, "snapshots/0"), kWire0);
  EXPECT_EQ(read_double_attribute(file.openGroup("snapshots/1"), "t"), sample(2500).t);
  EXPECT_EQ(read_rings(file, "snapshots/1", "surface"), kSurface1);
  EXPECT_EQ(read_rings(file, "snapshots/1", "grain"), kGrains1);
  EXPECT_EQ(read_wire(file, "snapshots/1"), kWire1);
  EXPECT_EQ(dims_of(file.openDataSet("snapshots/1/grain_vertices")), (std::vector<hsize_t>{0, 2}));

  const H5::Group result = file.openGroup("result");
  EXPECT_EQ(result.getNumAttrs(), 4);
  EXPECT_EQ(read_double_attribute(result, "removal_rate_m_per_s"), 1.25e-9);
  EXPECT_EQ(read_int_attribute(result, "steps"), 123456789012);
  EXPECT_EQ(read_string_attribute(result, "stop_reason"), "sim_time");
  EXPECT_EQ(read_double_attribute(result, "rz_m"), 3.5e-7);

  if (!keep) std::remove(path.c_str());
}

TEST(RunRecord, RowsAreWrittenAChunkAtATimeAndAtFlush) {
  const std::string path = record_path("chunks");
  RunRecorder recorder(path);
  for (int i = 0; i < 1023; ++i) recorder.add_sample(sample(i));
  {
    const H5::H5File file(path, H5F_ACC_RDONLY);  // the same file, opened again in-process
    EXPECT_EQ(rows_of(file, "time_series/t"), 0);
  }
  recorder.add_sample(sample(1023));
  {
    const H5::H5File file(path, H5F_ACC_RDONLY);
    EXPECT_EQ(rows_of(file, "time_series/t"), 1024);
  }
  recorder.add_sample(sample(1024));
  recorder.add_event(event(0));
  recorder.flush();
  {
    const H5::H5File file(path, H5F_ACC_RDONLY);
    EXPECT_EQ(rows_of(file, "time_series/t"), 1025);
    EXPECT_EQ(rows_of(file, "events/grain"), 1);
  }
  recorder.close();
  std::remove(path.c_str());
}

TEST(RunRecord, DestructorWritesTheBufferedRows) {
  const std::string path = record_path("destructor");
  {
    RunRecorder recorder(path);
    for (int i = 0; i < 10; ++i) recorder.add_sample(sample(i));
    recorder.add_event(event(2));
  }
  const H5::H5File file(path, H5F_ACC_RDONLY);
  EXPECT_EQ(read_doubles(file, "time_series/wire_y_m").at(9), sample(9).wire_y_m);
  EXPECT_EQ(read_ints(file, "events/grain"), (std::vector<std::int64_t>{event(2).grain}));
  EXPECT_FALSE(file.nameExists("scene"));  // never set: left out, not empty
  std::remove(path.c_str());
}

TEST(RunRecord, BadPathIsAClearError) {
  const std::string path = "/nonexistent-kerf-dir/sub/run.h5";
  try {
    RunRecorder recorder(path);
    FAIL() << "no error for " << path;
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
  }
}

TEST(RunRecord, ReplacingSceneAndResultsKeepsTheLast) {
  const std::string path = record_path("replace");
  {
    RunRecorder recorder(path);
    recorder.set_scene("{\"seed\":1}");
    recorder.set_scene("{\"seed\":2}");
    recorder.set_result("x", 1.5);
    recorder.set_result("x", 7);  // another type: replaced, not an error
  }
  const H5::H5File file(path, H5F_ACC_RDONLY);
  std::string scene;
  const H5::DataSet dataset = file.openDataSet("scene");
  dataset.read(scene, dataset.getStrType());
  EXPECT_EQ(scene, "{\"seed\":2}");
  EXPECT_EQ(read_int_attribute(file.openGroup("result"), "x"), 7);
  std::remove(path.c_str());
}

TEST(RunRecord, UseAfterCloseIsALogicError) {
  const std::string path = record_path("closed");
  RunRecorder recorder(path);
  recorder.close();
  recorder.close();  // idempotent
  EXPECT_FALSE(recorder.is_open());
  EXPECT_THROW(recorder.add_sample(sample(0)), std::logic_error);
  EXPECT_THROW(recorder.set_result("x", 1.0), std::logic_error);
  EXPECT_THROW(recorder.add_snapshot(0.0, kSurface0, kGrains0, kWire0), std::logic_error);
  std::remove(path.c_str());
}

TEST(RunRecord, RingsOfConvexPolygons) {
  const Vec2 v[] = {{0, 0}, {2e-6, 0}, {1e-6, 1e-6}};
  const ConvexPolygon triangle = ConvexPolygon::validated(v, "triangle");
  EXPECT_EQ(ring_of(triangle), (Ring{{0, 0}, {2e-6, 0}, {1e-6, 1e-6}}));
  const std::vector<ConvexPolygon> polygons = {triangle, triangle};
  EXPECT_EQ(rings_of(polygons).size(), 2u);
}

}  // namespace
}  // namespace kerf

namespace kerf {
namespace {

void expect_rings(const std::vector<Ring>& got, const std::vector<Ring>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t p = 0; p < want.size(); ++p) {
    ASSERT_EQ(got[p].size(), want[p].size()) << p;
    for (std::size_t v = 0; v < want[p].size(); ++v) {
      EXPECT_EQ(got[p][v][0], want[p][v][0]);
      EXPECT_EQ(got[p][v][1], want[p][v][1]);
    }
  }
}

TEST(RunRecord, OneSnapshotReadsBackByNumberFromEitherEnd) {
  const std::string path = record_path("one_snapshot");
  write_known_record(path);
  const RecordedSnapshotAt last = read_recorded_snapshot(path, -1);
  ASSERT_TRUE(last.snapshot.has_value());
  EXPECT_EQ(last.index, 1);
  EXPECT_EQ(last.count, 2);
  EXPECT_EQ(last.snapshot->t, sample(2500).t);
  expect_rings(last.snapshot->surface, kSurface1);
  expect_rings(last.snapshot->grains, kGrains1);
  expect_rings({last.snapshot->wire}, {kWire1});
  for (std::int64_t index : {std::int64_t{0}, std::int64_t{-2}}) {
    const RecordedSnapshotAt first = read_recorded_snapshot(path, index);
    ASSERT_TRUE(first.snapshot.has_value()) << index;
    EXPECT_EQ(first.index, 0);
    EXPECT_EQ(first.snapshot->t, sample(1000).t);
    expect_rings(first.snapshot->surface, kSurface0);
    expect_rings(first.snapshot->grains, kGrains0);
    expect_rings({first.snapshot->wire}, {kWire0});
  }
  // The same as the whole history's, to the bit.
  const RecordedHistory history = read_recorded_history(path, 1.0);
  ASSERT_EQ(history.snapshots.size(), 2u);
  expect_rings(history.snapshots[0].surface, kSurface0);
  for (std::int64_t beyond : {std::int64_t{2}, std::int64_t{-3}, std::int64_t{1000}}) {
    const RecordedSnapshotAt none = read_recorded_snapshot(path, beyond);
    EXPECT_FALSE(none.snapshot.has_value()) << beyond;
    EXPECT_EQ(none.count, 2);
  }
  try {
    read_recorded_snapshot(path + ".missing", -1);
    ADD_FAILURE() << "a missing file was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".missing"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

void expect_sample_equals(const TimeSample& got, const TimeSample& want, int row) {
  EXPECT_EQ(got.t, want.t) << row;
  EXPECT_EQ(got.steps, want.steps) << row;
  EXPECT_EQ(got.surface_position_m, want.surface_position_m) << row;
  EXPECT_EQ(got.removal_rate_m_per_s, want.removal_rate_m_per_s) << row;
  EXPECT_EQ(got.removal_rate_stderr_m_per_s, want.removal_rate_stderr_m_per_s) << row;
  EXPECT_EQ(got.kinetic_j, want.kinetic_j) << row;
  EXPECT_EQ(got.energy_residual, want.energy_residual) << row;
  EXPECT_EQ(got.wire_y_m, want.wire_y_m) << row;
  EXPECT_EQ(got.events, want.events) << row;
}

TEST(RunRecord, TimeSeriesThinsToEvenRowsWithTheFirstAndTheLast) {
  const std::string path = record_path("thinned");
  write_known_record(path);
  // 3000 rows into 100: every 31st (ceil(2999 / 99)), rows 0 to 2976, then the last, 2999.
  const RecordedTimeSeries thinned = read_recorded_time_series(path, 100);
  EXPECT_EQ(thinned.count, kSamples);
  EXPECT_EQ(thinned.stride, 31);
  ASSERT_EQ(thinned.samples.size(), 98u);
  for (std::size_t k = 0; k + 1 < thinned.samples.size(); ++k) {
    expect_sample_equals(thinned.samples[k], sample(static_cast<int>(31 * k)), static_cast<int>(31 * k));
  }
  expect_sample_equals(thinned.samples.back(), sample(kSamples - 1), kSamples - 1);

  // Every budget gives at most that many rows, evenly spaced, ending on the last.
  for (std::int64_t budget : {2, 3, 7, 99, 1000, 1500, 2999, 3000, 5000}) {
    const RecordedTimeSeries s = read_recorded_time_series(path, budget);
    ASSERT_LE(static_cast<std::int64_t>(s.samples.size()), budget) << budget;
    ASSERT_GE(s.samples.size(), 2u) << budget;
    EXPECT_EQ(s.samples.front().t, sample(0).t) << budget;
    EXPECT_EQ(s.samples.back().t, sample(kSamples - 1).t) << budget;
    if (budget >= kSamples) {
      EXPECT_EQ(s.samples.size(), static_cast<std::size_t>(kSamples)) << budget;
    }
    // Fewer than half the budget would mean the stride was chosen too coarse.
    EXPECT_GE(2 * static_cast<std::int64_t>(s.samples.size()), std::min<std::int64_t>(budget, kSamples)) << budget;
    for (std::size_t k = 1; k + 1 < s.samples.size(); ++k) {
      EXPECT_EQ(s.samples[k].steps - s.samples[k - 1].steps, 7 * s.stride) << budget << " row " << k;
    }
  }
  // The whole series, thinned by nothing, is the history's.
  const RecordedHistory history = read_recorded_history(path, 1.0);
  const RecordedTimeSeries whole = read_recorded_time_series(path, kSamples);
  ASSERT_EQ(whole.samples.size(), history.samples.size());
  for (std::size_t k = 0; k < whole.samples.size(); ++k) {
    expect_sample_equals(whole.samples[k], history.samples[k], static_cast<int>(k));
  }

  EXPECT_THROW(read_recorded_time_series(path, 1), std::invalid_argument);
  try {
    read_recorded_time_series(path + ".missing", 10);
    ADD_FAILURE() << "a missing file was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".missing"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(RunRecord, TimeSeriesOfARecordWithoutSamplesIsEmpty) {
  const std::string path = record_path("no_samples");
  {
    RunRecorder recorder(path);
    recorder.set_scene(kScene);
    recorder.close();
  }
  const RecordedTimeSeries none = read_recorded_time_series(path, 10);
  EXPECT_EQ(none.count, 0);
  EXPECT_TRUE(none.samples.empty());
  std::remove(path.c_str());
}

}  // namespace
}  // namespace kerf
