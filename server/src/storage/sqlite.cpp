#include "storage/sqlite.hpp"

#include "storage/durable_file.hpp"

namespace tauex::server::sqlite {

[[noreturn]] void throwDatabaseError(sqlite3* db, int rc) {
  const int primary = rc & 0xff;
  const bool full = primary == SQLITE_FULL ||
                    (primary == SQLITE_IOERR && isStorageFullErrno(sqlite3_system_errno(db)));
  throw StorageError("database", sqlite3_errmsg(db), full);
}

void execSql(sqlite3* db, const char* sql) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &message);
  sqlite3_free(message);
  if (rc != SQLITE_OK) throwDatabaseError(db, rc);
}

}  // namespace tauex::server::sqlite
