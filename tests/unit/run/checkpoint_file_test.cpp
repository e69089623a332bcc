// The side file of periodic checkpoints: what is written reads back exactly; a torn, foreign
// or missing one is never half-read (the record's own checkpoint is used, or a clear error).
#include "kerf/run/checkpoint_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "fresh_record_path.h"

namespace kerf {
namespace {

std::string fresh_record_path(const std::string& name) { return kerf::fresh_record_path("kerf-checkpoint-file", name); }

std::vector<std::uint8_t> pattern(std::size_t n) {
  std::vector<std::uint8_t> bytes(n);
  for (std::size_t k = 0; k < n; ++k) bytes[k] = static_cast<std::uint8_t>(k * 37 + 11);
  return bytes;
}

TEST(CheckpointFile, ReadsBackExactlyAndTheLatestWins) {
  const std::string record = fresh_record_path("exact.h5");
  write_checkpoint_file(record, "{\"seed\":1}", pattern(1000), 1e-6);
  write_checkpoint_file(record, "{\"seed\":2}", pattern(4321), 2.5e-6);
  const RecordedCheckpoint c = read_latest_checkpoint(record);
  EXPECT_EQ(c.scene, "{\"seed\":2}");
  EXPECT_EQ(c.bytes, pattern(4321));
  EXPECT_EQ(c.t, 2.5e-6);
  EXPECT_FALSE(std::filesystem::exists(checkpoint_file_path(record) + ".tmp"));
}

TEST(CheckpointFile, ATornFileIsRefusedNotHalfRead) {
  const std::string record = fresh_record_path("torn.h5");
  write_checkpoint_file(record, "{}", pattern(5000), 1.0);
  const std::string side = checkpoint_file_path(record);
  std::filesystem::resize_file(side, std::filesystem::file_size(side) - 100);
  try {
    read_latest_checkpoint(record);
    FAIL() << "a torn checkpoint was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("torn.h5"), std::string::npos) << e.what();
  }
}

TEST(CheckpointFile, AFlippedByteIsRefused) {
  const std::string record = fresh_record_path("flipped.h5");
  write_checkpoint_file(record, "{}", pattern(300), 1.0);
  const std::string side = checkpoint_file_path(record);
  std::fstream f(side, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(40);
  f.put('\x7f');
  f.close();
  EXPECT_THROW(read_latest_checkpoint(record), std::runtime_error);
}

TEST(CheckpointFile, NoCheckpointAnywhereNamesTheRecord) {
  const std::string record = fresh_record_path("none.h5");
  try {
    read_latest_checkpoint(record);
    FAIL() << "found a checkpoint where there is none";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("none.h5"), std::string::npos) << e.what();
  }
}

TEST(CheckpointFile, AnUnwritablePlaceIsAClearError) {
  EXPECT_THROW(write_checkpoint_file("/nonexistent-dir/run.h5", "{}", pattern(10), 0.0), std::runtime_error);
}

}  // namespace
}  // namespace kerf
