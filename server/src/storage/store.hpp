#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "storage/experiment_store.hpp"
#include "storage/run_store.hpp"
#include "storage/sqlite.hpp"

namespace tauex::server {

/// Persistent state of the server in one SQLite database (sqlite::Database: one writer, a
/// read-only connection, a reserve for a full disk): the runs (RunStore), the experiments
/// (ExperimentStore) and the uploaded scenes and robots. Files live next to the database.
class Store {
 public:
  /// Opens (creating if needed) DATA_DIR/tauex.db and creates DATA_DIR.
  /// \throws tauex::Error io_error when the directory or database cannot be opened.
  explicit Store(const std::string& data_dir);

  const std::string& dataDir() const { return database_.dataDir(); }
  RunStore& runs() { return runs_; }
  ExperimentStore& experiments() { return experiments_; }

  /// Uploaded scenes or robots in upload order: (id, upload document).
  using Uploads = std::vector<std::pair<std::string, nlohmann::json>>;
  /// Keeps an upload in `table` ("scenes" or "robots").
  void putUpload(const char* table, const std::string& id, const nlohmann::json& upload);
  /// The uploads of `table` ("scenes" or "robots").
  Uploads uploads(const char* table) const;

 private:
  sqlite::Database database_;
  RunStore runs_;
  ExperimentStore experiments_;
};

/// The current time as RFC 3339 UTC with milliseconds ("2026-01-02T03:04:05.678Z").
std::string nowRfc3339();

}  // namespace tauex::server
