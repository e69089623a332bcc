// The store's schema and how a connection is set up: PRAGMAs, and the migrations that take a
// database from its PRAGMA user_version to the version this build knows. Internal to
// kerf_store.
#pragma once

#include <functional>
#include <string>
#include <vector>

struct sqlite3;

namespace kerf::store::detail {

// migrations()[v] takes a database from user_version v to v + 1, inside the transaction that
// then sets user_version. Steps are history: once released, a step never changes; a new
// schema is a new step.
using Migration = std::function<void(sqlite3* db, const std::string& path)>;
const std::vector<Migration>& migrations();

int user_version(sqlite3* db, const std::string& path);

// Sets the busy timeout, refuses (StoreError) a database of a schema newer than `known`
// before changing anything in it, then turns on foreign keys, WAL and synchronous FULL (or
// NORMAL: Store::Sync says why either).
void configure_connection(sqlite3* db, const std::string& path, int known, bool sync_full);

// Runs the steps from the database's user_version to `target`, each in its own transaction
// together with its new user_version, so that a crash leaves a whole version.
void migrate(sqlite3* db, const std::string& path, int target);

}  // namespace kerf::store::detail
