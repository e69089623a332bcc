#include "store/store.h"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include "kerf/json/message_json.h"
#include "kerf/spec/canonical_json.h"
#include "kerf/spec/text_choices.h"
#include "store/page_token.h"
#include "store/result_columns.h"
#include "store/schema.h"
#include "store/sqlite_statement.h"
#include "kerf/util/format.h"

namespace kerf::store {

namespace v1 = kerf::v1;
using detail::Statement;
using detail::Transaction;

namespace {

// "?, ?, ?" for an IN list of n values.
std::string placeholders(std::size_t n) {
  std::string out;
  for (std::size_t k = 0; k < n; ++k) out.append(k ? ", ?" : "?");
  return out;
}

template <class Message>
Message parse_blob(const std::string& bytes, const std::string& path, const std::string& what) {
  Message m;
  if (!m.ParseFromString(bytes)) {
    std::string message = path;
    message.append(": ").append(what).append(": the stored message does not parse");
    throw StoreError(message);
  }
  recover_text_choices(m);  // a job or scene stored while the choices were text
  return m;
}

// --- Jobs ---

void write_labels(sqlite3* db, const std::string& path, const v1::Job& job) {
  Statement remove(db, path, "DELETE FROM job_labels WHERE job_id = ?");
  remove.bind_text(job.job_id()).run();
  for (const auto& [key, value] : job.labels()) {
    Statement insert(db, path, "INSERT INTO job_labels (job_id, key, value) VALUES (?, ?, ?)");
    insert.bind_text(job.job_id()).bind_text(key).bind_text(value).run();
  }
}

std::vector<v1::Job> read_jobs(Statement& s, const std::string& path) {
  std::vector<v1::Job> jobs;
  while (s.step()) jobs.push_back(parse_blob<v1::Job>(s.column_blob(0), path, "a job"));
  return jobs;
}

// --- Results ---

// The columns every result row has before the queryable ones of result_columns.h.
// put_result binds them in this order.
constexpr const char* kResultFixedColumns[] = {
    "hash", "model_version", "job_id", "succeeded", "error",
    "scene_json", "scene", "result", "result_json",
    "artifact_path", "artifact_bytes", "host", "started_unix_s", "finished_unix_s",
};

// INSERT of a whole row. A succeeded result replaces whatever the hash had; a failed one only
// a failed one (the WHERE of the upsert), so that a succeeded result is never lost to a
// failed rerun (--no-cache) of the same physics.
std::string result_upsert_sql(bool succeeded) {
  std::vector<std::string> names(std::begin(kResultFixedColumns), std::end(kResultFixedColumns));
  for (const detail::ResultColumn& c : detail::result_columns()) names.emplace_back(c.column);
  std::string sql = "INSERT INTO results (";
  for (std::size_t k = 0; k < names.size(); ++k) sql.append(k ? ", " : "").append(names[k]);
  sql.append(") VALUES (").append(placeholders(names.size())).append(") ON CONFLICT (hash) DO UPDATE SET ");
  for (std::size_t k = 1; k < names.size(); ++k) {
    sql.append(k > 1 ? ", " : "").append(names[k]).append(" = excluded.").append(names[k]);
  }
  if (!succeeded) sql.append(" WHERE results.succeeded = 0");
  return sql;
}

void bind_value(Statement& s, const detail::ColumnValue& value) {
  if (const auto* i = std::get_if<std::int64_t>(&value)) {
    s.bind_int(*i);
  } else if (const auto* x = std::get_if<double>(&value)) {
    s.bind_real(*x);
  } else {
    s.bind_text(std::get<std::string>(value));
  }
}

// The query's WHERE clause and its values, in the order of their '?'.
struct Filter {
  std::string where = "succeeded = 1";
  std::vector<detail::ColumnValue> values;
};

[[noreturn]] void refuse_range(const v1::Range& range, const std::string& why) {
  std::string message = "cannot query on '";
  message.append(range.field()).append("': ").append(why).append("; the fields there are: ");
  const std::vector<std::string> fields = Store::queryable_fields();
  for (std::size_t k = 0; k < fields.size(); ++k) message.append(k ? ", " : "").append(fields[k]);
  throw QueryError(message);
}

Filter query_filter(const v1::QueryResultsRequest& request, const std::string& own_version) {
  Filter f;
  // Every range is checked before anything is run, so that a bad one is an error, not an
  // empty answer.
  for (const v1::Range& range : request.ranges()) {
    const detail::ResultColumn* column = detail::range_column(range.field());
    if (column == nullptr) refuse_range(range, "no such field");
    if ((range.has_min() && std::isnan(range.min())) || (range.has_max() && std::isnan(range.max()))) {
      refuse_range(range, "a bound is NaN");
    }
    if (range.has_min() && range.has_max() && range.min() > range.max()) {
      refuse_range(range, "min " + format_number(range.min()) + " > max " + format_number(range.max()));
    }
    if (range.has_min()) {
      f.where.append(" AND ").append(column->column).append(" >= ?");
      f.values.emplace_back(range.min());
    }
    if (range.has_max()) {
      f.where.append(" AND ").append(column->column).append(" <= ?");
      f.values.emplace_back(range.max());
    }
  }
  if (!request.grits().empty()) {
    f.where.append(" AND grains_grit IN (").append(placeholders(static_cast<std::size_t>(request.grits_size()))).append(")");
    for (const std::string& grit : request.grits()) f.values.emplace_back(grit);
  }
  if (request.model_version() != "*") {
    f.where.append(" AND model_version = ?");
    f.values.emplace_back(request.model_version().empty() ? own_version : request.model_version());
  }
  return f;
}

}  // namespace

Store::Store(const std::string& path, Sync sync) : path_(path) {
  const int status = sqlite3_open_v2(path_.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  try {
    if (status != SQLITE_OK) detail::throw_sqlite(db_, path_, "cannot open the database");
    detail::configure_connection(db_, path_, kSchemaVersion, sync == Sync::kFull);
    detail::migrate(db_, path_, kSchemaVersion);
  } catch (...) {
    // The destructor does not run for a constructor that throws; sqlite3_open_v2 gives a
    // handle even when it fails.
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw;
  }
}

Store::~Store() { sqlite3_close_v2(db_); }

Store::Sync Store::sync() {
  std::lock_guard lock(mutex_);
  Statement s(db_, path_, "PRAGMA synchronous");
  return s.step() && s.column_int(0) >= 2 ? Sync::kFull : Sync::kNormal;  // 2 FULL, 3 EXTRA
}

int Store::schema_version() {
  std::lock_guard lock(mutex_);
  return detail::user_version(db_, path_);
}

void Store::insert_job(const v1::Job& job) {
  std::lock_guard lock(mutex_);
  Transaction transaction(db_, path_);
  // seq: one past the largest, in the same statement, so that it counts submissions even
  // across processes (the write lock is held from BEGIN IMMEDIATE).
  Statement insert(db_, path_,
                   "INSERT INTO jobs (job_id, hash, state, priority, seq, submitted_unix_s, finished_unix_s, job) "
                   "VALUES (?, ?, ?, ?, (SELECT COALESCE(MAX(seq), 0) + 1 FROM jobs), ?, ?, ?)");
  insert.bind_text(job.job_id()).bind_text(job.hash()).bind_int(job.state()).bind_int(job.priority());
  insert.bind_real(job.submitted_unix_s()).bind_real(job.finished_unix_s()).bind_blob(job.SerializeAsString());
  try {
    insert.run();
  } catch (const StoreError& e) {
    // Name the job: SQLite's "UNIQUE constraint failed: jobs.job_id" does not.
    std::string message = e.what();
    message.append(" (inserting job '").append(job.job_id()).append("')");
    throw StoreError(message);
  }
  write_labels(db_, path_, job);
  transaction.commit();
}

void Store::update_job(const v1::Job& job) {
  std::lock_guard lock(mutex_);
  Transaction transaction(db_, path_);
  Statement update(db_, path_,
                   "UPDATE jobs SET hash = ?, state = ?, priority = ?, submitted_unix_s = ?, finished_unix_s = ?, "
                   "job = ? WHERE job_id = ?");
  update.bind_text(job.hash()).bind_int(job.state()).bind_int(job.priority()).bind_real(job.submitted_unix_s());
  update.bind_real(job.finished_unix_s());
  update.bind_blob(job.SerializeAsString()).bind_text(job.job_id());
  update.run();
  if (update.changes() == 0) {
    std::string message = path_;
    message.append(": cannot update job '").append(job.job_id()).append("': there is no such job");
    throw StoreError(message);
  }
  write_labels(db_, path_, job);
  transaction.commit();
}

std::optional<v1::Job> Store::job(const std::string& job_id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, path_, "SELECT job FROM jobs WHERE job_id = ?");
  s.bind_text(job_id);
  if (!s.step()) return std::nullopt;
  return parse_blob<v1::Job>(s.column_blob(0), path_, "job '" + job_id + "'");
}

std::vector<v1::Job> Store::jobs_in_states(const std::vector<v1::JobState::Value>& states) {
  std::lock_guard lock(mutex_);
  if (states.empty()) return {};
  Statement s(db_, path_,
              "SELECT job FROM jobs WHERE state IN (" + placeholders(states.size()) +
                  ") ORDER BY priority DESC, seq ASC");
  for (v1::JobState::Value state : states) s.bind_int(state);
  return read_jobs(s, path_);
}

v1::ListResponse Store::list_jobs(const v1::ListRequest& request, int max_rows, std::size_t max_bytes) {
  // Checked before the lock and the query: a bad token is an error, not an empty page.
  const bool after_a_page = !request.page_token().empty();
  const std::int64_t after_seq = after_a_page ? decode_job_page_token(request.page_token()) : 0;
  const int page = std::min(request.limit() > 0 ? request.limit() : kDefaultListRows, max_rows);
  // Only the message is read (and seq, for the token): the other columns are copies of its
  // fields, for SQL to select on.
  std::string sql = "SELECT job, seq FROM jobs WHERE 1";
  if (!request.states().empty()) {
    sql.append(" AND state IN (").append(placeholders(static_cast<std::size_t>(request.states_size()))).append(")");
  }
  for (std::size_t k = 0; k < request.labels().size(); ++k) {
    sql.append(" AND EXISTS (SELECT 1 FROM job_labels l WHERE l.job_id = jobs.job_id AND l.key = ? AND l.value = ?)");
  }
  if (after_a_page) sql.append(" AND seq < ?");
  sql.append(" ORDER BY seq DESC LIMIT ?");
  std::lock_guard lock(mutex_);
  Statement s(db_, path_, sql);
  for (int state : request.states()) s.bind_int(state);
  for (const auto& [key, value] : request.labels()) s.bind_text(key).bind_text(value);
  if (after_a_page) s.bind_int(after_seq);
  s.bind_int(page + 1);  // one more than the page: whether there is a next one

  v1::ListResponse response;
  std::int64_t last_seq = 0;
  std::size_t bytes = 0;
  while (s.step()) {
    if (response.jobs_size() == page || (response.jobs_size() > 0 && bytes >= max_bytes)) {
      response.set_next_page_token(encode_job_page_token(last_seq));
      break;
    }
    *response.add_jobs() = parse_blob<v1::Job>(s.column_blob(0), path_, "a job");
    bytes += response.jobs(response.jobs_size() - 1).ByteSizeLong();
    last_seq = s.column_int(1);
  }
  return response;
}

void Store::put_result(const ResultRecord& record) {
  std::lock_guard lock(mutex_);
  Statement s(db_, path_, result_upsert_sql(record.succeeded));
  s.bind_text(record.hash).bind_text(record.model_version).bind_text(record.job_id);
  s.bind_int(record.succeeded ? 1 : 0).bind_text(record.error);
  s.bind_text(kerf::canonical_json(record.scene)).bind_blob(record.scene.SerializeAsString());
  s.bind_blob(record.result.SerializeAsString()).bind_text(message_json_text(record.result));
  s.bind_text(record.artifact_path).bind_int(record.artifact_bytes).bind_text(record.host);
  s.bind_real(record.started_unix_s).bind_real(record.finished_unix_s);
  for (const detail::ResultColumn& c : detail::result_columns()) bind_value(s, c.value(record.scene, record.result));
  s.run();
}

int Store::forget_artifact(const std::string& artifact_path) {
  std::lock_guard lock(mutex_);
  Statement s(db_, path_, "UPDATE results SET artifact_path = '', artifact_bytes = 0 WHERE artifact_path = ?");
  s.bind_text(artifact_path);
  s.run();
  return sqlite3_changes(db_);
}

int Store::forget_finished_jobs(double before_unix_s) {
  std::lock_guard lock(mutex_);
  Statement s(db_, path_,
              "DELETE FROM jobs WHERE state IN (?, ?, ?) AND finished_unix_s > 0 AND finished_unix_s < ?");
  s.bind_int(kerf::v1::JobState::SUCCEEDED).bind_int(kerf::v1::JobState::FAILED).bind_int(kerf::v1::JobState::CANCELLED);
  s.bind_real(before_unix_s);
  s.run();
  return sqlite3_changes(db_);
}

std::optional<ResultRecord> Store::cached_result(const std::string& hash) { return result_row(hash, true); }

std::optional<ResultRecord> Store::stored_result(const std::string& hash) { return result_row(hash, false); }

std::optional<ResultRecord> Store::result_row(const std::string& hash, bool succeeded_only) {
  std::lock_guard lock(mutex_);
  Statement s(db_, path_,
              std::string("SELECT hash, model_version, job_id, scene, result, error, artifact_path, artifact_bytes, host, "
                          "started_unix_s, finished_unix_s, succeeded FROM results WHERE hash = ?") +
                  (succeeded_only ? " AND succeeded = 1" : ""));
  s.bind_text(hash);
  if (!s.step()) return std::nullopt;
  ResultRecord r;
  r.hash = s.column_text(0);
  r.model_version = s.column_text(1);
  r.job_id = s.column_text(2);
  r.scene = parse_blob<v1::Scene>(s.column_blob(3), path_, "the scene of result " + hash);
  r.result = parse_blob<v1::RunResult>(s.column_blob(4), path_, "result " + hash);
  r.succeeded = s.column_int(11) != 0;
  r.error = s.column_text(5);
  r.artifact_path = s.column_text(6);
  r.artifact_bytes = s.column_int(7);
  r.host = s.column_text(8);
  r.started_unix_s = s.column_real(9);
  r.finished_unix_s = s.column_real(10);
  return r;
}

v1::QueryResultsResponse Store::query(const v1::QueryResultsRequest& request, const std::string& own_version,
                                      int max_rows, std::size_t max_bytes) {
  Filter filter = query_filter(request, own_version);
  if (!request.page_token().empty()) {
    // After the last row of the previous page, in the order below.
    const PagePosition after = decode_page_token(request.page_token());
    filter.where.append(" AND (finished_unix_s < ? OR (finished_unix_s = ? AND hash > ?))");
    filter.values.emplace_back(after.finished_unix_s);
    filter.values.emplace_back(after.finished_unix_s);
    filter.values.emplace_back(after.hash);
  }
  const int page = request.limit() > 0 ? std::min(request.limit(), max_rows) : max_rows;
  std::string sql =
      "SELECT hash, model_version, job_id, scene, result, host, finished_unix_s, artifact_bytes FROM results WHERE ";
  sql.append(filter.where).append(" ORDER BY finished_unix_s DESC, hash LIMIT ?");
  std::lock_guard lock(mutex_);
  Statement s(db_, path_, sql);
  for (const detail::ColumnValue& value : filter.values) bind_value(s, value);
  s.bind_int(page + 1);  // one more than the page: whether there is a next one

  v1::QueryResultsResponse response;
  auto& rows = *response.mutable_rows();
  std::size_t bytes = 0;
  while (s.step()) {
    if (rows.size() == page || (!rows.empty() && bytes >= max_bytes)) {
      const v1::ResultRow& last = rows[rows.size() - 1];
      response.set_next_page_token(encode_page_token({last.finished_unix_s(), last.hash()}));
      break;
    }
    v1::ResultRow& row = *rows.Add();
    row.set_hash(s.column_text(0));
    row.set_model_version(s.column_text(1));
    row.set_job_id(s.column_text(2));
    *row.mutable_scene() = parse_blob<v1::Scene>(s.column_blob(3), path_, "the scene of result " + row.hash());
    *row.mutable_result() = parse_blob<v1::RunResult>(s.column_blob(4), path_, "result " + row.hash());
    row.set_host(s.column_text(5));
    row.set_finished_unix_s(s.column_real(6));
    row.set_artifact_bytes(s.column_int(7));
    bytes += row.ByteSizeLong();
  }
  return response;
}

std::vector<std::string> Store::queryable_fields() { return detail::range_fields(); }

}  // namespace kerf::store
