// Keeping <data-dir>/runs within a disk budget (kerf-server --max-record-gb): the run records
// of finished work are deleted oldest first until the rest fit. A record that belongs to a job
// still queued or running is never deleted (a resumed run reads its checkpoint from it). The
// result stays in the database with its numbers; only the HDF5 record (kerf download) goes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace kerf::server {

struct RecordFile {
  std::filesystem::path path;
  std::uintmax_t bytes = 0;
  std::filesystem::file_time_type written;
};

// The *.h5 files of `runs`, and the *.h5.part pieces of uploads on their way, oldest first (ties by name, so that the order is the same on every
// call). A file that vanishes while it is listed is left out.
std::vector<RecordFile> list_records(const std::filesystem::path& runs);

// Which of `records` (oldest first) to delete so that the rest fit in `budget_bytes`: the oldest
// that `in_use` does not claim, until the total is within the budget. A budget of 0 means none.
std::vector<RecordFile> records_over_budget(const std::vector<RecordFile>& records, std::uintmax_t budget_bytes,
                                            const std::function<bool(const RecordFile&)>& in_use);

// The name of attempt `attempt` of a job's record, "job-1a2b-3.h5", and the job id such a name
// starts with: both sides of the one naming scheme.
std::string record_file_name(const std::string& job_id, int attempt);
std::string record_job_id(const std::filesystem::path& record);

}  // namespace kerf::server
