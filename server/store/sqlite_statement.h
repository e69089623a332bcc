// Thin RAII over SQLite's C API for the store: a prepared statement with bound parameters
// (values never go into SQL text), a write transaction, and the one way errors are reported
// (StoreError naming the database file, what was being done, and SQLite's message).
// Internal to kerf_store; callers hold the store's lock.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace kerf::store::detail {

// Throws StoreError "<path>: <what>: <sqlite3_errmsg(db)>".
[[noreturn]] void throw_sqlite(sqlite3* db, const std::string& path, std::string_view what);

// Runs SQL without parameters (schema scripts, PRAGMAs, BEGIN/COMMIT); may hold several
// statements.
void exec(sqlite3* db, const std::string& path, const std::string& sql);

class Statement {
 public:
  Statement(sqlite3* db, const std::string& path, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are bound in order, left to right, as the SQL's '?' appear.
  Statement& bind_int(std::int64_t value);
  Statement& bind_real(double value);
  Statement& bind_text(std::string_view value);
  Statement& bind_blob(std::string_view bytes);

  bool step();  // true: a row is ready; false: done. Throws StoreError on any error.
  void run();   // steps a statement that returns no rows
  int changes() const;  // rows changed by the last run()

  std::int64_t column_int(int column) const;
  double column_real(int column) const;
  std::string column_text(int column) const;
  std::string column_blob(int column) const;

 private:
  [[noreturn]] void fail(std::string_view what) const;

  sqlite3* db_;
  const std::string& path_;
  sqlite3_stmt* stmt_ = nullptr;
  int next_parameter_ = 1;
};

// BEGIN IMMEDIATE: the write lock is taken at the start (waiting out the busy timeout), so
// that a transaction never fails half way for want of it. Rolled back unless committed.
class Transaction {
 public:
  Transaction(sqlite3* db, const std::string& path);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  sqlite3* db_;
  const std::string& path_;
  bool open_ = true;
};

}  // namespace kerf::store::detail
