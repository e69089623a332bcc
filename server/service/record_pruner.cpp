#include "service/record_pruner.h"

#include <algorithm>
#include <numeric>
#include <system_error>

namespace kerf::server {

std::vector<RecordFile> list_records(const std::filesystem::path& runs) {
  std::vector<RecordFile> out;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(runs, error)) {
    // Records, and the pieces of one on its way from a worker: they take the disk too.
    const std::string name = entry.path().filename().string();
    const bool part = name.size() > 8 && name.compare(name.size() - 8, 8, ".h5.part") == 0;
    if (entry.path().extension() != ".h5" && !part) continue;
    RecordFile file{entry.path(), entry.file_size(error), {}};
    if (error) continue;
    file.written = entry.last_write_time(error);
    if (error) continue;
    out.push_back(std::move(file));
  }
  std::sort(out.begin(), out.end(), [](const RecordFile& a, const RecordFile& b) {
    return a.written != b.written ? a.written < b.written : a.path < b.path;
  });
  return out;
}

std::vector<RecordFile> records_over_budget(const std::vector<RecordFile>& records, std::uintmax_t budget_bytes,
                                            const std::function<bool(const RecordFile&)>& in_use) {
  std::vector<RecordFile> doomed;
  if (budget_bytes == 0) return doomed;
  std::uintmax_t total = std::accumulate(records.begin(), records.end(), std::uintmax_t{0},
                                         [](std::uintmax_t sum, const RecordFile& r) { return sum + r.bytes; });
  for (const RecordFile& record : records) {
    if (total <= budget_bytes) break;
    if (in_use(record)) continue;
    doomed.push_back(record);
    total -= record.bytes;
  }
  return doomed;
}

std::string record_file_name(const std::string& job_id, int attempt) {
  return job_id + "-" + std::to_string(attempt) + ".h5";
}

std::string record_job_id(const std::filesystem::path& record) {
  const std::string stem = record.stem().string();
  const std::size_t dash = stem.rfind('-');
  return dash == std::string::npos ? stem : stem.substr(0, dash);
}

}  // namespace kerf::server
