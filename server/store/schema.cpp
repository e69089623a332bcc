#include "store/schema.h"

#include <sqlite3.h>

#include <google/protobuf/util/json_util.h>

#include "kerf/json/message_json.h"
#include "kerf/v1/run.pb.h"
#include "kerf/v1/service.pb.h"
#include "store/sqlite_statement.h"
#include "store/store.h"

namespace kerf::store::detail {

namespace {

// Version 1: the job queue (each job as its kerf.v1.Job message plus the columns that select
// and order it; labels in their own table so that List filters in SQL) and the results, with
// the scene parameters and metrics of result_columns.h as columns.
constexpr const char* kVersion1 = R"sql(
CREATE TABLE jobs (
  job_id TEXT PRIMARY KEY NOT NULL,
  hash TEXT NOT NULL,
  state INTEGER NOT NULL,
  priority INTEGER NOT NULL,
  seq INTEGER NOT NULL UNIQUE,
  submitted_unix_s REAL NOT NULL,
  job BLOB NOT NULL
);
CREATE INDEX jobs_by_state ON jobs (state, priority DESC, seq);
CREATE TABLE job_labels (
  job_id TEXT NOT NULL REFERENCES jobs (job_id) ON DELETE CASCADE,
  key TEXT NOT NULL,
  value TEXT NOT NULL,
  PRIMARY KEY (job_id, key)
);
CREATE INDEX job_labels_by_pair ON job_labels (key, value);
CREATE TABLE results (
  hash TEXT PRIMARY KEY NOT NULL,
  model_version TEXT NOT NULL,
  job_id TEXT NOT NULL,
  succeeded INTEGER NOT NULL,
  error TEXT NOT NULL,
  scene_json TEXT NOT NULL,
  scene BLOB NOT NULL,
  result BLOB NOT NULL,
  result_json TEXT NOT NULL,
  artifact_path TEXT NOT NULL,
  artifact_bytes INTEGER NOT NULL,
  host TEXT NOT NULL,
  started_unix_s REAL NOT NULL,
  finished_unix_s REAL NOT NULL,
  seed INTEGER,
  window_length_um REAL,
  grains_count INTEGER,
  grains_grit TEXT,
  wire_speed_m_per_s REAL,
  wire_pressure_pa REAL,
  slurry_enabled INTEGER,
  slurry_viscosity_pa_s REAL,
  fracture_enabled INTEGER,
  fracture_critical_force_n REAL,
  run_sim_time_s REAL,
  numerics_integrator TEXT,
  removal_rate_m_per_s REAL,
  removal_rate_stderr_m_per_s REAL,
  rz_m REAL,
  preston_m2_per_n REAL,
  sim_time_s REAL,
  steps INTEGER,
  wall_s REAL,
  removal_events INTEGER,
  energy_relative_residual REAL,
  median_crack_depth_mean_m REAL,
  median_crack_depth_max_m REAL
);
CREATE INDEX results_newest ON results (succeeded, finished_unix_s DESC);
CREATE INDEX results_by_version ON results (model_version, finished_unix_s DESC);
)sql";

// Version 2: a result is one message (kerf.v1.RunResult, every field of kerf-sim run --json),
// where version 1 kept 13 of its fields in the BLOB and the whole as a JSON string inside it
// (its field 14, now reserved) and in result_json. Each row's message is read back from that
// JSON, which has every field, and its BLOB and result_json are written anew. The hash, and so
// the cache key, stays the same; so do the queryable columns (the same values).
void results_as_one_message(sqlite3* db, const std::string& path) {
  std::vector<std::pair<std::string, std::string>> rows;  // hash, the version-1 JSON
  {
    Statement s(db, path, "SELECT hash, result_json FROM results");
    while (s.step()) rows.emplace_back(s.column_text(0), s.column_text(1));
  }
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = true;  // a key an older kerf-sim wrote and this one does not
  for (const auto& [hash, json] : rows) {
    kerf::v1::RunResult result;
    const auto parsed = google::protobuf::util::JsonStringToMessage(json, &result, options);
    if (!parsed.ok()) {
      throw StoreError(path + ": result " + hash + " cannot be migrated to schema 2: its JSON does not read (" +
                       std::string(parsed.message()) + ")");
    }
    Statement update(db, path, "UPDATE results SET result = ?, result_json = ? WHERE hash = ?");
    update.bind_blob(result.SerializeAsString()).bind_text(message_json_text(result)).bind_text(hash);
    update.run();
  }
}

// Version 3: jobs.finished_unix_s, so that finished jobs past an age can leave the table
// (kerf-server --keep-jobs) by an indexed query rather than by reading every job's BLOB.
void jobs_finished_column(sqlite3* db, const std::string& path) {
  bool has_column = false;  // a database taken back to an older version by hand may have it
  {
    Statement columns(db, path, "SELECT 1 FROM pragma_table_info('jobs') WHERE name = 'finished_unix_s'");
    has_column = columns.step();
  }
  if (!has_column) exec(db, path, "ALTER TABLE jobs ADD COLUMN finished_unix_s REAL NOT NULL DEFAULT 0");
  std::vector<std::pair<std::string, double>> finished;
  {
    Statement s(db, path, "SELECT job_id, job FROM jobs");
    while (s.step()) {
      kerf::v1::Job job;
      const std::string blob = s.column_blob(1);
      if (job.ParseFromString(blob) && job.finished_unix_s() > 0.0) finished.emplace_back(s.column_text(0), job.finished_unix_s());
    }
  }
  for (const auto& [id, t] : finished) {
    Statement update(db, path, "UPDATE jobs SET finished_unix_s = ? WHERE job_id = ?");
    update.bind_real(t).bind_text(id);
    update.run();
  }
  exec(db, path, "CREATE INDEX IF NOT EXISTS jobs_by_end ON jobs (state, finished_unix_s)");
}

// A PRAGMA's single value as text (PRAGMAs take no bound parameters).
std::string pragma_text(sqlite3* db, const std::string& path, const std::string& pragma) {
  Statement s(db, path, "PRAGMA " + pragma);
  return s.step() ? s.column_text(0) : std::string();
}

}  // namespace

const std::vector<Migration>& migrations() {
  static const std::vector<Migration> steps = {
      [](sqlite3* db, const std::string& path) { exec(db, path, kVersion1); },
      results_as_one_message,
      jobs_finished_column,
  };
  return steps;
}

int user_version(sqlite3* db, const std::string& path) {
  Statement s(db, path, "PRAGMA user_version");
  return s.step() ? static_cast<int>(s.column_int(0)) : 0;
}

void configure_connection(sqlite3* db, const std::string& path, int known, bool sync_full) {
  if (sqlite3_busy_timeout(db, 5000) != SQLITE_OK) throw_sqlite(db, path, "cannot set the busy timeout");

  const int found = user_version(db, path);
  if (found > known) {
    std::string message = path;
    message.append(": the database has schema version ").append(std::to_string(found));
    message.append(", newer than the version this build knows (").append(std::to_string(known));
    message.append("); refusing to open it");
    throw StoreError(message);
  }

  exec(db, path, "PRAGMA foreign_keys = ON");
  // journal_mode answers with the mode it ended in; a file system without shared memory
  // (some network mounts) stays in its old mode, and the store would not be what it claims.
  const std::string mode = pragma_text(db, path, "journal_mode = WAL");
  if (mode != "wal" && !(path == ":memory:" && mode == "memory")) {
    throw StoreError(path + ": cannot use write-ahead logging (journal_mode is '" + mode + "')");
  }
  exec(db, path, sync_full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL");
}

void migrate(sqlite3* db, const std::string& path, int target) {
  const std::vector<Migration>& steps = migrations();
  if (static_cast<int>(steps.size()) != target) {
    throw StoreError(path + ": this build has " + std::to_string(steps.size()) + " migration steps for schema version " +
                     std::to_string(target));
  }
  for (;;) {
    Transaction transaction(db, path);
    // Read again under the write lock: another process may have migrated meanwhile.
    const int version = user_version(db, path);
    if (version >= target) return;  // the transaction rolls back; nothing was written
    steps[static_cast<std::size_t>(version)](db, path);
    // The version is this build's own integer, not a value from outside.
    exec(db, path, "PRAGMA user_version = " + std::to_string(version + 1));
    transaction.commit();
  }
}

}  // namespace kerf::store::detail
