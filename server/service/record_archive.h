// The run records of a server's jobs, <data-dir>/runs: where each attempt writes, which earlier
// attempt a new one goes on from, the records that arrive from remote executors in pieces, the
// disk budget (record_pruner.h), and what an earlier server left behind. Knows nothing of the
// queue: the scheduler says which jobs are in use.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "kerf/io/run_record.h"
#include "kerf/v1/service.pb.h"
#include "store/store.h"

namespace kerf::server {

class RecordArchive {
 public:
  // `max_record_bytes` 0: no budget.
  RecordArchive(store::Store& store, std::filesystem::path runs_dir, std::uintmax_t max_record_bytes);

  const std::filesystem::path& runs_dir() const { return runs_dir_; }
  std::string record_path(const kerf::v1::Job& job, int attempt) const;
  // The record the job's current attempt writes (or receives).
  std::string current_record_path(const kerf::v1::Job& job) const { return record_path(job, job.attempts()); }

  // The latest checkpoint of the job's earlier attempts that is of this scene and readable,
  // with the record it is in: where a new attempt goes on from (none: it starts over).
  struct ResumePoint {
    std::string record_path;
    RecordedCheckpoint checkpoint;
  };
  std::optional<ResumePoint> resume_point(const kerf::v1::Job& job) const;

  // A finished job's earlier attempts' records, and their checkpoint side files: its last
  // record carries what they held.
  void remove_earlier_attempts(const kerf::v1::Job& job);
  // The record, its name included, on disk for good (fsync of it and of runs/): before its job
  // is marked done. "" or why not.
  std::string make_durable(const std::string& record_path);
  // Deletes the oldest records of finished work while the runs are over budget; a record of a
  // job `in_use` says is queued or running is kept. Its results forget the path.
  void prune(const std::function<bool(const std::string& job_id)>& in_use);
  // At start-up: the uploads an earlier server, stopped or killed mid-way, will never finish.
  void remove_partial_uploads();

  // A record that arrives in pieces from a remote executor, into `<record>.part` and renamed to
  // the record once complete. One upload per lease; pieces of one upload wait for each other
  // only. A piece that would take the upload past `most_bytes` is refused (kOverLimit).
  void begin_upload(const std::string& lease_id, const std::string& record_path, std::int64_t most_bytes);
  // Appends a piece at `offset`, which must be the bytes received so far (kInvalidArgument),
  // and returns the bytes received; a piece wholly among them already (sent again after a lost
  // answer) is answered with the count and not written. An upload that has ended (kept,
  // discarded, or never begun) is kFailedPrecondition.
  std::int64_t append(const std::string& lease_id, std::int64_t offset, std::string_view data);
  // Ends the upload: the record is in place when `bytes` arrived ("" then), otherwise why not.
  std::string keep_upload(const std::string& lease_id, std::int64_t bytes);
  // Ends the upload without its record (a cancel, an expiry, a run that failed).
  void discard_upload(const std::string& lease_id);

 private:
  struct Upload {
    std::mutex mutex;  // one piece at a time; guards the three below
    bool open = true;
    std::string part_path;
    std::string record_path;
    std::int64_t received = 0;
    std::int64_t most_bytes = 0;
  };
  // The upload of `lease_id`, taken out of the map when `end` (null when there is none).
  std::shared_ptr<Upload> upload(const std::string& lease_id, bool end);

  store::Store& store_;
  std::filesystem::path runs_dir_;
  std::uintmax_t max_record_bytes_;
  std::mutex prune_mutex_;  // one pruning at a time (two runs may end together)
  std::mutex uploads_mutex_;
  std::map<std::string, std::shared_ptr<Upload>> uploads_;  // by lease id
};

}  // namespace kerf::server
