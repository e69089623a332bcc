// The checkpoints a run writes while it goes (RunControl::checkpoint_interval_wall_s), so that a
// run killed outright can go on. They go to a small file beside the run record,
// `<record>.checkpoint`, written whole to a temporary file, synced and renamed over the last
// one: a kill at any moment leaves the previous checkpoint or the new one, never a torn one.
// An HDF5 file killed while open promises nothing, so the record's own /checkpoint is written
// only at a clean end (and the side file is then removed).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "kerf/io/run_record.h"

namespace kerf {

std::string checkpoint_file_path(const std::string& record_path);

// Throws std::runtime_error naming the file when it cannot be written.
void write_checkpoint_file(const std::string& record_path, std::string_view scene_json,
                           std::span<const std::uint8_t> bytes, double t);

// The newest checkpoint of a run: the side file if there is one that reads back whole (the run
// did not end cleanly), else the record's own. Throws std::runtime_error naming the files when
// neither has one.
RecordedCheckpoint read_latest_checkpoint(const std::string& record_path);

}  // namespace kerf
