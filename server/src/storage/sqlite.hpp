#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

#include <sqlite3.h>

#include "tauex/core/events.hpp"

// The small SQLite layer under the stores: the database of a data directory with its two
// connections, errors that name a full disk, transactions that roll back on failure, prepared
// statements.

namespace tauex::server::sqlite {

/// The error of a failed SQLite call: a StorageError, full() when the disk (or quota) is full.
[[noreturn]] void throwDatabaseError(sqlite3* db, int rc);

/// Runs `sql`. \throws StorageError.
void execSql(sqlite3* db, const std::string& sql);

/// BEGIN on construction; ROLLBACK on scope exit unless commit() succeeded, so that a failed
/// write never leaves a transaction open for the statements after it.
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { execSql(db_, "BEGIN"); }
  ~Transaction() {
    // SQLite may have rolled back already (e.g. on SQLITE_FULL): only roll back what is open.
    if (!committed_ && sqlite3_get_autocommit(db_) == 0) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    }
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit() {
    execSql(db_, "COMMIT");
    committed_ = true;
  }

 private:
  sqlite3* db_;
  bool committed_ = false;
};

/// A prepared statement, finalised on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    const int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr);
    if (rc != SQLITE_OK) throwDatabaseError(db, rc);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(int i, double v) {
    sqlite3_bind_double(stmt_, i, v);
    return *this;
  }
  Statement& bind(int i, std::int64_t v) {
    sqlite3_bind_int64(stmt_, i, v);
    return *this;
  }
  /// Binds `values` to the parameters 1, 2, … in order.
  template <typename... Values>
  Statement& bindAll(const Values&... values) {
    int i = 0;
    (bind(++i, values), ...);
    return *this;
  }
  /// true while rows come; throws on error.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throwDatabaseError(db_, rc);
  }
  std::string text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
  double real(int col) const { return sqlite3_column_double(stmt_, col); }
  std::int64_t integer(int col) const { return sqlite3_column_int64(stmt_, col); }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// The database DATA_DIR/tauex.db (WAL, synchronous=FULL, foreign keys): one writing connection
/// behind a mutex, so there is exactly one writer, and a read-only connection behind its own, so
/// that with WAL reads never wait for a writer's commit (and its fsync) and see every commit made
/// before they start. 1 MiB of the data directory is held in reserve and released to record a
/// run's or an experiment's end when the disk is full.
class Database {
 public:
  /// Opens (creating if needed) DATA_DIR/tauex.db and creates DATA_DIR.
  /// \throws tauex::Error io_error when the directory or database cannot be opened.
  explicit Database(const std::string& data_dir);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  /// A connection, locked for the holder's scope.
  struct Connection {
    std::unique_lock<std::mutex> lock;
    sqlite3* db;
  };
  Connection writer() { return {std::unique_lock<std::mutex>(mutex_), db_}; }
  Connection reader() const { return {std::unique_lock<std::mutex>(read_mutex_), reader_}; }

  const std::string& dataDir() const { return data_dir_; }
  /// DATA_DIR/FOLDER/ID, created on demand.
  std::string folder(const std::string& folder, const std::string& id) const;
  /// Removes DATA_DIR/FOLDER/ID and all it holds (nothing when it does not exist).
  void removeFolder(const std::string& folder, const std::string& id) const;

  /// With the writer held: takes DATA_DIR/.space-reserve (1 MiB) if it is not held; no space:
  /// stays without.
  void holdReserve();
  /// With the writer held: runs `write`; when it fails because the disk is full, releases the
  /// reserve and runs it once more, so that the end of a run or experiment is recorded on a full
  /// disk.
  void writeWithReserve(const std::function<void()>& write);

 private:
  std::string data_dir_;
  bool reserve_held_ = false;  // guarded by mutex_ (after construction)
  sqlite3* db_ = nullptr;
  std::mutex mutex_;
  sqlite3* reader_ = nullptr;  // read-only connection for the queries
  mutable std::mutex read_mutex_;
};

/// The ordinal the next row of `table` gets: one more than its largest (1 for an empty table),
/// so that ordinals give the creation order. Call with the writer held.
std::int64_t nextOrdinal(sqlite3* db, const std::string& table);

/// A status column as stored; a value this server does not know (a newer server's) reads as
/// interrupted, which no code path resumes or overwrites.
inline RunStatus statusColumn(const std::string& text) {
  return parseRunStatus(text).value_or(RunStatus::kInterrupted);
}

}  // namespace tauex::server::sqlite
