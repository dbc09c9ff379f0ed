#include "storage/store.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>

namespace tauex::server {

using sqlite::execSql;
using sqlite::Statement;

std::string nowRfc3339() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

Store::Store(const std::string& data_dir)
    : database_(data_dir), runs_(database_), experiments_(database_) {
  const auto c = database_.writer();
  // The uploads of POST /scenes and (added later) POST /robots.
  for (const char* table : {"scenes", "robots"}) {
    execSql(c.db, std::string("CREATE TABLE IF NOT EXISTS ") + table +
                      " (id TEXT PRIMARY KEY, ordinal INTEGER NOT NULL, upload TEXT NOT NULL, "
                      "created_at TEXT NOT NULL)");
  }
}

void Store::putUpload(const char* table, const std::string& id, const nlohmann::json& upload) {
  const auto c = database_.writer();
  Statement s(c.db, "INSERT INTO " + std::string(table) +
                        " (id, ordinal, upload, created_at) VALUES (?,?,?,?)");
  s.bindAll(id, sqlite::nextOrdinal(c.db, table), upload.dump(), nowRfc3339()).step();
}

Store::Uploads Store::uploads(const char* table) const {
  const auto c = database_.reader();
  Uploads out;
  Statement s(c.db, "SELECT id, upload FROM " + std::string(table) + " ORDER BY ordinal");
  while (s.step()) out.emplace_back(s.text(0), nlohmann::json::parse(s.text(1)));
  return out;
}

}  // namespace tauex::server
