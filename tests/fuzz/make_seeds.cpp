// Writes seed inputs that only a run of this build can make: from a recorded run of the fuzz
// world's scene (fuzz_world.h), the run checkpoint its record holds and the world checkpoint
// inside that; and page tokens as the store writes them. Usage: kerf-fuzz-seeds CORPUS_DIR, which gets
// CORPUS_DIR/<target>/seed_* files. tests/fuzz/run.sh adds them to its copy of the corpus, so
// that the checkpoint seeds always fit this build's layout (the committed ones may be of an
// older one).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "fuzz_world.h"
#include "kerf/io/run_record.h"
#include "kerf/run/scene_run.h"
#include "store/page_token.h"

namespace fs = std::filesystem;

namespace {

void write(const fs::path& path, std::span<const std::uint8_t> bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void write_text(const fs::path& path, const std::string& text) {
  write(path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: kerf-fuzz-seeds CORPUS_DIR\n");
    return 2;
  }
  const fs::path corpus = argv[1];
  // The record is the checkpoints' source, not a seed: fuzz_run_record's inputs are edits.
  const fs::path record = fs::temp_directory_path() / ("kerf-fuzz-seeds-" + std::to_string(getpid()) + ".h5");

  // A real run, recorded: the time series, the snapshots, the events and the checkpoint.
  kerf::RunControl control;
  control.record_path = record.string();
  kerf::run_scene(kerf::fuzz::fuzz_scene(), control);

  // The run checkpoint in it: [world bytes' size][world checkpoint][run measures].
  const kerf::RecordedCheckpoint recorded = kerf::read_recorded_checkpoint(record.string());
  write(corpus / "run_checkpoint" / "seed_run_checkpoint", recorded.bytes);
  std::uint64_t world_size = 0;
  std::memcpy(&world_size, recorded.bytes.data(), sizeof world_size);
  write(corpus / "checkpoint" / "seed_checkpoint",
        std::span(recorded.bytes).subspan(sizeof world_size, static_cast<std::size_t>(world_size)));

  // Page tokens: a position with a result's hash, one at t = 0, and a job's.
  write_text(corpus / "page_token" / "seed_result",
             kerf::store::encode_page_token({1.7e9 + 0.25, "3f2a9c0d4b5e6f708192a3b4c5d6e7f8091a2b3c4d5e6f708192a3b4c5d6e7f8"}));
  write_text(corpus / "page_token" / "seed_result_zero", kerf::store::encode_page_token({0.0, "00"}));
  write_text(corpus / "page_token" / "seed_job", kerf::store::encode_job_page_token(41));
  std::printf("kerf-fuzz-seeds: %s (record %ju bytes, checkpoint %zu bytes)\n", corpus.c_str(),
              static_cast<std::uintmax_t>(fs::file_size(record)), recorded.bytes.size());
  fs::remove(record);
  return 0;
}
