#include "storage/sqlite.hpp"

#include <filesystem>

#include "storage/durable_file.hpp"
#include "tauex/core/error.hpp"

namespace tauex::server::sqlite {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kReserveBytes = 1u << 20;  // space held back to record failures
constexpr const char* kReserveFile = ".space-reserve";

// Opens `path` with `flags`; on failure closes what opened and throws io_error.
sqlite3* open(const std::string& path, int flags, const std::string& what) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string message = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw Error(ErrorCode::kIoError, path, "cannot open the database" + what + ": " + message);
  }
  sqlite3_busy_timeout(db, 5000);
  return db;
}

}  // namespace

[[noreturn]] void throwDatabaseError(sqlite3* db, int rc) {
  const int primary = rc & 0xff;
  const bool full = primary == SQLITE_FULL ||
                    (primary == SQLITE_IOERR && isStorageFullErrno(sqlite3_system_errno(db)));
  throw StorageError("database", sqlite3_errmsg(db), full);
}

void execSql(sqlite3* db, const std::string& sql) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
  sqlite3_free(message);
  if (rc != SQLITE_OK) throwDatabaseError(db, rc);
}

std::int64_t nextOrdinal(sqlite3* db, const std::string& table) {
  Statement next(db, "SELECT COALESCE(MAX(ordinal), 0) + 1 FROM " + table);
  next.step();
  return next.integer(0);
}

Database::Database(const std::string& data_dir) : data_dir_(data_dir) {
  std::error_code ec;
  fs::create_directories(data_dir_, ec);
  TAUEX_CHECK(!ec, ErrorCode::kIoError, data_dir_,
              "cannot create the data directory: " + ec.message());
  const std::string path = (fs::path(data_dir_) / "tauex.db").string();
  db_ = open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, "");
  try {
    execSql(db_, "PRAGMA journal_mode=WAL");
    execSql(db_, "PRAGMA synchronous=FULL");
    execSql(db_, "PRAGMA foreign_keys=ON");
    reader_ = open(path, SQLITE_OPEN_READONLY, " for reading");
  } catch (...) {
    sqlite3_close(db_);
    throw;
  }
  holdReserve();
}

Database::~Database() {
  sqlite3_close(reader_);
  sqlite3_close(db_);
}

std::string Database::folder(const std::string& folder, const std::string& id) const {
  const fs::path dir = fs::path(data_dir_) / folder / id;
  std::error_code ec;
  fs::create_directories(dir, ec);
  return dir.string();
}

void Database::removeFolder(const std::string& folder, const std::string& id) const {
  std::error_code ec;
  fs::remove_all(fs::path(data_dir_) / folder / id, ec);
}

void Database::holdReserve() {
  if (reserve_held_) return;
  try {
    writeFileDurably((fs::path(data_dir_) / kReserveFile).string(),
                     std::string(kReserveBytes, '\0'));
    reserve_held_ = true;
  } catch (const StorageError&) {
    // No space for it now: taken again after a later successful insert.
  }
}

void Database::writeWithReserve(const std::function<void()>& write) {
  try {
    write();
  } catch (const StorageError& e) {
    if (!e.full() || !reserve_held_) throw;
    std::error_code ec;
    fs::remove(fs::path(data_dir_) / kReserveFile, ec);
    reserve_held_ = false;
    write();
  }
}

}  // namespace tauex::server::sqlite
