#include "store/sqlite_statement.h"

#include <sqlite3.h>

#include "store/store.h"

namespace kerf::store::detail {

void throw_sqlite(sqlite3* db, const std::string& path, std::string_view what) {
  std::string message;
  message.reserve(path.size() + what.size() + 64);
  message.append(path).append(": ").append(what).append(": ");
  message.append(db != nullptr ? sqlite3_errmsg(db) : "out of memory");
  throw StoreError(message);
}

void exec(sqlite3* db, const std::string& path, const std::string& sql) {
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) {
    std::string what = "cannot run '";
    what.append(sql.substr(0, 60)).append(sql.size() > 60 ? "...'" : "'");
    throw_sqlite(db, path, what);
  }
}

Statement::Statement(sqlite3* db, const std::string& path, const std::string& sql) : db_(db), path_(path) {
  if (sqlite3_prepare_v2(db_, sql.c_str(), static_cast<int>(sql.size()), &stmt_, nullptr) != SQLITE_OK) {
    std::string what = "cannot prepare '";
    what.append(sql.substr(0, 60)).append(sql.size() > 60 ? "...'" : "'");
    fail(what);
  }
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::fail(std::string_view what) const { throw_sqlite(db_, path_, what); }

Statement& Statement::bind_int(std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, next_parameter_++, value) != SQLITE_OK) fail("cannot bind an integer");
  return *this;
}

Statement& Statement::bind_real(double value) {
  if (sqlite3_bind_double(stmt_, next_parameter_++, value) != SQLITE_OK) fail("cannot bind a number");
  return *this;
}

Statement& Statement::bind_text(std::string_view value) {
  // SQLITE_TRANSIENT: SQLite copies, so the caller's string may go before step().
  if (sqlite3_bind_text64(stmt_, next_parameter_++, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8) !=
      SQLITE_OK) {
    fail("cannot bind a text");
  }
  return *this;
}

Statement& Statement::bind_blob(std::string_view bytes) {
  // A zero-length blob, not NULL, for an empty message: the columns are NOT NULL.
  const int status = bytes.empty() ? sqlite3_bind_zeroblob(stmt_, next_parameter_++, 0)
                                   : sqlite3_bind_blob64(stmt_, next_parameter_++, bytes.data(), bytes.size(),
                                                         SQLITE_TRANSIENT);
  if (status != SQLITE_OK) fail("cannot bind a blob");
  return *this;
}

bool Statement::step() {
  const int status = sqlite3_step(stmt_);
  if (status == SQLITE_ROW) return true;
  if (status == SQLITE_DONE) return false;
  fail("cannot run a statement");
}

void Statement::run() {
  while (step()) {
  }
}

int Statement::changes() const { return sqlite3_changes(db_); }

std::int64_t Statement::column_int(int column) const { return sqlite3_column_int64(stmt_, column); }

double Statement::column_real(int column) const { return sqlite3_column_double(stmt_, column); }

std::string Statement::column_text(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  return text != nullptr ? std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)))
                         : std::string();
}

std::string Statement::column_blob(int column) const {
  const auto* bytes = static_cast<const char*>(sqlite3_column_blob(stmt_, column));
  return bytes != nullptr ? std::string(bytes, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)))
                          : std::string();
}

Transaction::Transaction(sqlite3* db, const std::string& path) : db_(db), path_(path) {
  exec(db_, path_, "BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
  // Nothing to report from a destructor: the error that brought us here is on its way.
  if (open_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  exec(db_, path_, "COMMIT");
  open_ = false;
}

}  // namespace kerf::store::detail
