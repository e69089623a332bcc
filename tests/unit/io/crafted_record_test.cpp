// Run records from outside (uploaded by remote workers) are read with their extents checked:
// a small file that declares millions of rows, a snapshot of 2^40 vertices, columns of
// different lengths, attributes of many values give std::runtime_error naming the file and the
// dataset, without allocating what they declare.
#include <gtest/gtest.h>

#include <H5Cpp.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "kerf/io/run_record.h"

namespace kerf {
namespace {

constexpr int kSamples = 3000;

std::string crafted_path(const std::string& name) {
  const std::string path = ::testing::TempDir() + "kerf_crafted_record_" + name + ".h5";
  std::remove(path.c_str());
  return path;
}

TimeSample sample(int i) {
  TimeSample s;
  s.t = (i + 1) * 1e-9;
  s.steps = 7 * i;
  s.wire_y_m = 2e-5 - i * 1e-10;
  s.events = i / 100;
  return s;
}

// A genuine small record: 3000 samples, two snapshots, a scene and a checkpoint.
void write_record(const std::string& path) {
  RunRecorder r(path);
  r.set_scene(R"({"seed":1})");
  for (int i = 0; i < kSamples; ++i) r.add_sample(sample(i));
  const Ring square = {{0.0, 0.0}, {1e-6, 0.0}, {1e-6, 1e-6}, {0.0, 1e-6}};
  r.add_snapshot(1e-7, std::vector<Ring>{square}, std::vector<Ring>{square, square}, square);
  r.add_snapshot(2e-7, std::vector<Ring>{square}, {}, square);
  r.set_checkpoint(std::vector<std::uint8_t>(100, 7), 2e-7);
  r.close();
}

// The message of the std::runtime_error `read` throws ("" if it throws none).
template <class Read>
std::string failure(Read read) {
  try {
    read();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

void expect_names(const std::string& message, const std::string& path, const std::string& dataset) {
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find(dataset), std::string::npos) << message;
}

TEST(CraftedRecord, AGenuineRecordStillReadsBack) {
  const std::string path = crafted_path("genuine");
  write_record(path);
  const RecordedTimeSeries s = read_recorded_time_series(path, 10);
  EXPECT_EQ(s.count, kSamples);
  ASSERT_GE(s.samples.size(), 2u);
  EXPECT_EQ(s.samples.back().t, sample(kSamples - 1).t);
  EXPECT_EQ(s.samples[1].steps, sample(static_cast<int>(s.stride)).steps);
  const RecordedHistory h = read_recorded_history(path, sample(2000).t);
  ASSERT_EQ(h.samples.size(), 2000u);  // rows 0..1999: t < t of row 2000
  EXPECT_EQ(h.samples[1999].wire_y_m, sample(1999).wire_y_m);
  EXPECT_EQ(h.snapshots.size(), 2u);
  const RecordedSnapshotAt last = read_recorded_snapshot(path, -1);
  ASSERT_TRUE(last.snapshot.has_value());
  EXPECT_EQ(last.snapshot->surface.size(), 1u);
  EXPECT_EQ(read_recorded_checkpoint(path).bytes, std::vector<std::uint8_t>(100, 7));
  std::remove(path.c_str());
}

TEST(CraftedRecord, MillionsOfRowsDeclaredInAFewChunksAreRefused) {
  const std::string path = crafted_path("rows");
  write_record(path);
  // Every column extended to `rows`, nothing written to the new rows: the file stays small.
  const auto extend_to = [&](hsize_t rows) {
    H5::H5File file(path, H5F_ACC_RDWR);
    const H5::Group series = file.openGroup("time_series");
    for (const char* name : {"t", "steps", "surface_position_m", "removal_rate_m_per_s", "removal_rate_stderr_m_per_s",
                             "kinetic_j", "energy_residual", "wire_y_m", "events"}) {
      series.openDataSet(name).extend(&rows);
    }
  };
  // 2^22 rows (32 MiB a column, within what a read may take) in 4096 chunks, 3 of them written.
  extend_to(hsize_t{1} << 22);
  const std::string thinned = failure([&] { read_recorded_time_series(path, 100); });
  expect_names(thinned, path, "time_series/t declares [4194304] elements in 4096 chunks; the file holds 3 of them");
  expect_names(failure([&] { read_recorded_history(path, 1.0); }), path, "time_series/t declares [4194304]");
  // 2^26 rows: beyond what one read may take, whatever the file holds.
  extend_to(hsize_t{1} << 26);
  expect_names(failure([&] { read_recorded_time_series(path, 100); }), path,
               "time_series/t declares [67108864] elements, more than the 268435456 bytes a read may take");
  EXPECT_LT(std::filesystem::file_size(path), 1u << 20);  // a small file
  std::remove(path.c_str());
}

TEST(CraftedRecord, AColumnOfAnotherLengthThanItsSiblingsIsRefused) {
  const std::string path = crafted_path("mismatch");
  write_record(path);
  {
    H5::H5File file(path, H5F_ACC_RDWR);
    H5::DataSet column = file.openDataSet("time_series/kinetic_j");
    const hsize_t rows = kSamples + 10;
    column.extend(&rows);
    const std::vector<double> extra(10, 1.0);
    H5::DataSpace space = column.getSpace();
    const hsize_t start = kSamples, count = 10;
    space.selectHyperslab(H5S_SELECT_SET, &count, &start);
    column.write(extra.data(), H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &count), space);
  }
  const std::string message = failure([&] { read_recorded_time_series(path, 100); });
  expect_names(message, path, "time_series/kinetic_j has 3010 rows; time_series/t has 3000");
  std::remove(path.c_str());
}

// A file of one snapshot whose surface has `vertices` rows declared, `written` of them written
// (chunked by 1024 rows).
void write_snapshot_file(const std::string& path, hsize_t vertices, hsize_t written) {
  H5::H5File file(path, H5F_ACC_TRUNC);
  H5::Group snapshots = file.createGroup("snapshots");
  const std::int64_t count = 1;
  snapshots.createAttribute("count", H5::PredType::NATIVE_INT64, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_INT64, &count);
  H5::Group group = snapshots.createGroup("0");
  const double t = 1e-7;
  group.createAttribute("t", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR)).write(H5::PredType::NATIVE_DOUBLE, &t);
  const hsize_t dims[] = {vertices, 2};
  const hsize_t chunk[] = {1024, 2};
  H5::DSetCreatPropList properties;
  properties.setChunk(2, chunk);
  const hsize_t max_dims[] = {H5S_UNLIMITED, 2};  // a chunk may then be longer than the rows
  H5::DataSet surface =
      group.createDataSet("surface_vertices", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims, max_dims), properties);
  if (written > 0) {
    const std::vector<double> xy(2 * written, 1e-6);
    H5::DataSpace space = surface.getSpace();
    const hsize_t start[] = {0, 0}, rows[] = {written, 2};
    space.selectHyperslab(H5S_SELECT_SET, rows, start);
    surface.write(xy.data(), H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, rows), space);
  }
  const std::int64_t offsets[] = {0, static_cast<std::int64_t>(vertices)};
  const hsize_t two = 2;
  group.createDataSet("surface_offsets", H5::PredType::NATIVE_INT64, H5::DataSpace(1, &two))
      .write(offsets, H5::PredType::NATIVE_INT64);
  const hsize_t none[] = {0, 2};
  const hsize_t zero = 0;
  group.createDataSet("grain_vertices", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, none));
  group.createDataSet("grain_offsets", H5::PredType::NATIVE_INT64, H5::DataSpace(1, &zero));
  group.createDataSet("wire_vertices", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, none));
}

TEST(CraftedRecord, ASnapshotOfTwoToTheFortyVerticesIsRefusedBeforeAllocating) {
  const std::string path = crafted_path("vertices");
  write_snapshot_file(path, hsize_t{1} << 40, 4);
  const std::string giant = failure([&] { read_recorded_snapshot(path, 0); });
  expect_names(giant, path, "/snapshots/0/surface_vertices declares [1099511627776, 2] elements");
  EXPECT_NE(giant.find("more than the 268435456 bytes a read may take"), std::string::npos) << giant;
  // Within the cap, but the file holds 1 of its 1024 chunks.
  write_snapshot_file(path, hsize_t{1} << 20, 4);
  const std::string sparse = failure([&] { read_recorded_snapshot(path, 0); });
  expect_names(sparse, path, "/snapshots/0/surface_vertices declares [1048576, 2] elements in 1024 chunks; the file holds 1");
  // And the same file with every row written reads back.
  write_snapshot_file(path, 3000, 3000);
  const RecordedSnapshotAt whole = read_recorded_snapshot(path, 0);
  ASSERT_TRUE(whole.snapshot.has_value());
  ASSERT_EQ(whole.snapshot->surface.size(), 1u);
  EXPECT_EQ(whole.snapshot->surface[0].size(), 3000u);
  std::remove(path.c_str());
}

TEST(CraftedRecord, AttributesOfManyValuesAndCountsBeyondTheGroupsAreRefused) {
  const std::string path = crafted_path("attributes");
  write_snapshot_file(path, 4, 4);
  {
    H5::H5File file(path, H5F_ACC_RDWR);
    H5::Group group = file.openGroup("snapshots/0");
    group.removeAttr("t");
    const hsize_t many = 1000;
    const std::vector<double> values(many, 1.0);
    group.createAttribute("t", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &many))
        .write(H5::PredType::NATIVE_DOUBLE, values.data());
  }
  expect_names(failure([&] { read_recorded_snapshot(path, 0); }), path, "attribute t holds 1000 values");
  {
    H5::H5File file(path, H5F_ACC_RDWR);
    H5::Group snapshots = file.openGroup("snapshots");
    snapshots.removeAttr("count");
    const std::int64_t count = std::int64_t{1} << 40;
    snapshots.createAttribute("count", H5::PredType::NATIVE_INT64, H5::DataSpace(H5S_SCALAR))
        .write(H5::PredType::NATIVE_INT64, &count);
  }
  expect_names(failure([&] { read_recorded_snapshot(path, -1); }), path,
               "snapshots attribute count = 1099511627776 is out of range; the group holds 1");
  std::remove(path.c_str());
}

TEST(CraftedRecord, ACheckpointThatIsNotWrittenOrNotOneRowIsRefused) {
  const std::string path = crafted_path("checkpoint");
  write_record(path);
  {
    H5::H5File file(path, H5F_ACC_RDWR);
    file.unlink("checkpoint");
    // 128 MiB declared, contiguous, never written: no storage at all.
    const hsize_t size = hsize_t{1} << 27;
    H5::DataSet c = file.createDataSet("checkpoint", H5::PredType::NATIVE_UINT8, H5::DataSpace(1, &size));
    const double t = 0.0;
    c.createAttribute("t", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR)).write(H5::PredType::NATIVE_DOUBLE, &t);
  }
  expect_names(failure([&] { read_recorded_checkpoint(path); }), path,
               "checkpoint declares [134217728] elements (134217728 bytes); the file holds 0 bytes of them");
  {
    H5::H5File file(path, H5F_ACC_RDWR);
    file.unlink("checkpoint");
    const hsize_t dims[] = {10, 10};
    file.createDataSet("checkpoint", H5::PredType::NATIVE_UINT8, H5::DataSpace(2, dims));
    file.unlink("scene");
    const hsize_t three = 3;
    file.createDataSet("scene", H5::StrType(H5::PredType::C_S1, H5T_VARIABLE), H5::DataSpace(1, &three));
  }
  expect_names(failure([&] { read_recorded_checkpoint(path); }), path, "scene is not one string");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace kerf
