#include "service/record_archive.h"

#include <cstdio>
#include <fstream>

#include "kerf/io/durable_file.h"
#include "kerf/run/checkpoint_file.h"
#include "service/record_pruner.h"
#include "service/service_error.h"
#include "kerf/spec/canonical_json.h"
#include "kerf/util/format.h"

namespace kerf::server {

RecordArchive::RecordArchive(store::Store& store, std::filesystem::path runs_dir, std::uintmax_t max_record_bytes)
    : store_(store), runs_dir_(std::move(runs_dir)), max_record_bytes_(max_record_bytes) {
  std::filesystem::create_directories(runs_dir_);
}

std::string RecordArchive::record_path(const kerf::v1::Job& job, int attempt) const {
  return (runs_dir_ / record_file_name(job.job_id(), attempt)).string();
}

std::optional<RecordArchive::ResumePoint> RecordArchive::resume_point(const kerf::v1::Job& job) const {
  const std::string scene_text = canonical_json(job.scene());
  for (int attempt = job.attempts() - 1; attempt >= 1; --attempt) {
    try {
      RecordedCheckpoint checkpoint = read_latest_checkpoint(record_path(job, attempt));
      if (checkpoint.scene == scene_text) return ResumePoint{record_path(job, attempt), std::move(checkpoint)};
    } catch (const std::exception&) {
      // No checkpoint there (the run died before its first one): try an older attempt.
    }
  }
  return std::nullopt;
}

void RecordArchive::remove_earlier_attempts(const kerf::v1::Job& job) {
  for (int attempt = 1; attempt < job.attempts(); ++attempt) {
    std::error_code ignored;  // none there (a run that died before writing): nothing to do
    std::filesystem::remove(record_path(job, attempt), ignored);
    // A run killed outright leaves its last checkpoint beside its record.
    std::filesystem::remove(checkpoint_file_path(record_path(job, attempt)), ignored);
  }
}

std::string RecordArchive::make_durable(const std::string& record_path) {
  try {
    sync_file(record_path);
    sync_directory_of(record_path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

void RecordArchive::remove_partial_uploads() {
  // No lease outlives its server, so every upload still in pieces at start-up is one that an
  // earlier server will never finish: its executor sends the whole record again to whichever
  // server leases it the job next.
  std::error_code error;
  int removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(runs_dir_, error)) {
    if (entry.path().extension() != ".part") continue;
    std::error_code ignored;
    removed += std::filesystem::remove(entry.path(), ignored) ? 1 : 0;
  }
  if (removed > 0) std::fprintf(stderr, "kerf-server: removed %d unfinished record upload(s) of an earlier server\n", removed);
}

void RecordArchive::prune(const std::function<bool(const std::string& job_id)>& in_use) {
  if (max_record_bytes_ == 0) return;
  std::lock_guard prune(prune_mutex_);
  // Listed before `in_use` is asked: a record made after the listing is not in it, and one in
  // it whose job is in use is kept.
  const std::vector<RecordFile> records = list_records(runs_dir_);
  const std::vector<RecordFile> doomed = records_over_budget(
      records, max_record_bytes_, [&](const RecordFile& r) { return in_use(record_job_id(r.path)); });
  std::size_t deleted = 0;
  std::uintmax_t freed = 0;
  for (const RecordFile& record : doomed) {
    std::error_code error;
    if (!std::filesystem::remove(record.path, error) || error) continue;
    ++deleted;
    freed += record.bytes;
    std::filesystem::remove(checkpoint_file_path(record.path.string()), error);
    try {
      store_.forget_artifact(record.path.string());
    } catch (const store::StoreError& e) {
      std::fprintf(stderr, "kerf-server: %s\n", e.what());
    }
  }
  if (deleted > 0) {
    std::fprintf(stderr, "kerf-server: run records over --max-record-gb %s: deleted the oldest %zu (%s MB)\n",
                 format_number(static_cast<double>(max_record_bytes_) / 1e9).c_str(), deleted,
                 format_number(static_cast<double>(freed) / 1e6).c_str());
  }
}

void RecordArchive::begin_upload(const std::string& lease_id, const std::string& record_path,
                                 std::int64_t most_bytes) {
  auto upload = std::make_shared<Upload>();
  upload->most_bytes = most_bytes;
  upload->record_path = record_path;
  upload->part_path = record_path + ".part";
  std::lock_guard lock(uploads_mutex_);
  uploads_[lease_id] = std::move(upload);
}

std::shared_ptr<RecordArchive::Upload> RecordArchive::upload(const std::string& lease_id, bool end) {
  std::lock_guard lock(uploads_mutex_);
  const auto it = uploads_.find(lease_id);
  if (it == uploads_.end()) return nullptr;
  std::shared_ptr<Upload> found = it->second;
  if (end) uploads_.erase(it);
  return found;
}

std::int64_t RecordArchive::append(const std::string& lease_id, std::int64_t offset, std::string_view data) {
  const std::shared_ptr<Upload> up = upload(lease_id, false);
  if (up) {
    std::lock_guard piece(up->mutex);
    if (up->open) {
      // A piece sent again because its answer was lost is here already: the answer is the
      // count, and the sender goes on from it instead of starting over.
      const auto size = static_cast<std::int64_t>(data.size());
      if (offset >= 0 && offset < up->received && offset + size <= up->received) return up->received;
      if (offset != up->received) {
        throw ServiceError(ErrorKind::kInvalidArgument, "offset = " + std::to_string(offset) +
                                                            " is not where the record stands: " +
                                                            std::to_string(up->received) + " bytes received");
      }
      if (size > up->most_bytes - up->received) {
        throw ServiceError(ErrorKind::kOverLimit,
                           "the record would pass " + std::to_string(up->most_bytes) +
                               " bytes, more than this job's scene can produce: the upload is refused");
      }
      // The first piece truncates: a file of this name is an earlier upload of the same attempt.
      std::ofstream out(up->part_path, std::ios::binary | (offset == 0 ? std::ios::trunc : std::ios::app));
      out.write(data.data(), static_cast<std::streamsize>(data.size()));
      out.close();
      if (!out) {
        throw ServiceError(ErrorKind::kInternal, "the run record '" + up->part_path + "' could not be written");
      }
      up->received += static_cast<std::int64_t>(data.size());
      return up->received;
    }
  }
  throw ServiceError(ErrorKind::kFailedPrecondition, "lease '" + lease_id + "' ended while its piece was on its way");
}

std::string RecordArchive::keep_upload(const std::string& lease_id, std::int64_t bytes) {
  const std::shared_ptr<Upload> up = upload(lease_id, true);
  if (!up) return bytes == 0 ? "" : "the run record never arrived";
  std::lock_guard piece(up->mutex);
  up->open = false;
  std::string failure;
  std::error_code error;
  if (bytes != up->received) {
    failure = "the run record arrived incomplete: " + std::to_string(up->received) + " of " + std::to_string(bytes) +
              " bytes";
  } else if (up->received > 0) {
    std::filesystem::rename(up->part_path, up->record_path, error);
    if (error) failure = "the run record could not be kept: " + error.message();
  }
  std::filesystem::remove(up->part_path, error);
  return failure;
}

void RecordArchive::discard_upload(const std::string& lease_id) {
  const std::shared_ptr<Upload> up = upload(lease_id, true);
  if (!up) return;
  std::lock_guard piece(up->mutex);
  up->open = false;
  std::error_code ignored;
  std::filesystem::remove(up->part_path, ignored);
}

}  // namespace kerf::server
