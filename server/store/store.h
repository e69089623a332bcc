// The server's SQLite database: the job queue (a job submitted is a job kept) and the result
// store that is the lab's shared database and the cache. One connection, WAL mode, a busy
// timeout, a schema version with migrations. Thread-safe: every call takes the store's lock.
//
// Jobs are kept as their kerf.v1.Job message plus the columns that select them (state,
// priority, submission order). Results are rows with the scene parameters and every metric as
// columns, so that QueryResults is SQL. Failed runs are recorded as results too, with their
// error, but never returned by cached_result() or query().
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "kerf/v1/service.pb.h"

struct sqlite3;

namespace kerf::store {

// A database error (open, migrate, read, write), naming the file and SQLite's message.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A query naming a field that is not a column, or a range with min > max (the message names
// the field and lists the fields there are), or a page token this server did not give.
class QueryError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct ResultRecord {
  std::string hash;
  std::string model_version;
  std::string job_id;
  kerf::v1::Scene scene;       // resolved
  kerf::v1::RunResult result;
  bool succeeded = true;       // false: a failed run, kept for the record
  std::string error;           // why it failed
  std::string artifact_path;   // the HDF5 run record; may be empty
  std::int64_t artifact_bytes = 0;
  std::string host;
  double started_unix_s = 0.0;
  double finished_unix_s = 0.0;
};

class Store {
 public:
  static constexpr int kSchemaVersion = 3;
  static constexpr int kDefaultListRows = 100;  // jobs in a List answer that asks no limit

  // How SQLite syncs a commit. kFull: every commit is on disk before it returns, so a job
  // reported done stays done through a power loss; the store is written a few times per job
  // (its states, its result), never per step, and outside the scheduler's lock, so the fsync
  // holds nothing up. kNormal (in WAL mode, durable against a crash of the process) spares that
  // fsync; a power loss may undo the last commits, and their jobs run again.
  enum class Sync { kFull, kNormal };

  // Opens or creates the database at `path` and migrates it to kSchemaVersion. Throws
  // StoreError; a database of a newer schema than this build knows is refused.
  explicit Store(const std::string& path, Sync sync = Sync::kFull);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  int schema_version();
  Sync sync();  // as SQLite reports it for this connection

  // Jobs. insert_job refuses an existing id (StoreError); update_job replaces by job_id.
  void insert_job(const kerf::v1::Job& job);
  void update_job(const kerf::v1::Job& job);
  std::optional<kerf::v1::Job> job(const std::string& job_id);
  // Jobs in any of `states`, in queue order: priority descending, then submission order.
  std::vector<kerf::v1::Job> jobs_in_states(const std::vector<kerf::v1::JobState::Value>& states);
  // A page ends once its messages reach this many bytes, whatever its rows (it holds one row at
  // least): an answer stays far inside gRPC's message limit however large the jobs' scenes and
  // labels are.
  static constexpr std::size_t kMostPageBytes = 4 << 20;

  // List: states (any, empty = all), labels (all must match), newest first, a page at a time:
  // the jobs after request.page_token, at most request.limit (0: 100) and never more than
  // `max_rows` or, once reached, `max_bytes`. next_page_token is set when more jobs match.
  // Throws QueryError for a bad token.
  kerf::v1::ListResponse list_jobs(const kerf::v1::ListRequest& request, int max_rows = 1000,
                                   std::size_t max_bytes = kMostPageBytes);

  // Results, keyed by hash (which includes the model version). A succeeded result replaces
  // whatever the hash had; a failed one never replaces a succeeded one.
  void put_result(const ResultRecord& record);
  // The succeeded result of `hash`, if there is one.
  std::optional<ResultRecord> cached_result(const std::string& hash);
  // The result of `hash` as stored, succeeded or failed (a run the stability guard stopped
  // keeps its record up to the stop), if there is one. Never a cache answer.
  std::optional<ResultRecord> stored_result(const std::string& hash);
  // The run record at `artifact_path` was deleted: the results that named it keep their numbers
  // and lose the path (artifact_path "", artifact_bytes 0). Returns how many rows said it.
  int forget_artifact(const std::string& artifact_path);
  // Removes the jobs that finished (SUCCEEDED, FAILED, CANCELLED) before `before_unix_s`, with
  // their labels; their results stay (the cache, QueryResults). Returns how many went.
  int forget_finished_jobs(double before_unix_s);
  // Succeeded results matching every range and grit, of `model_version` ("" = `own_version`,
  // "*" = all), newest first (ties in hash order), a page at a time: the rows after
  // request.page_token, at most request.limit of them and never more than `max_rows` (limit 0:
  // `max_rows`). The answer's next_page_token is set when more rows match. Throws QueryError
  // for an unknown field or a bad token.
  kerf::v1::QueryResultsResponse query(const kerf::v1::QueryResultsRequest& request,
                                       const std::string& own_version, int max_rows = 1000,
                                       std::size_t max_bytes = kMostPageBytes);
  // The fields a Range may name (scene paths and result metrics).
  static std::vector<std::string> queryable_fields();

 private:
  std::optional<ResultRecord> result_row(const std::string& hash, bool succeeded_only);

  std::mutex mutex_;
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace kerf::store
