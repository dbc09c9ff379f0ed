#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>

namespace tauex::server {

/// One line per answered request: time, peer, method, path, status, body bytes, duration.
/// `2026-12-18T13:00:00.000Z 127.0.0.1 GET /api/v1/health 200 312 0.21ms`. Thread-safe; each
/// line is written whole. Control characters and spaces in the path are escaped (%XX), so a
/// line always has the same fields.
class AccessLog {
 public:
  /// \param where "-" for standard output, "" for no log, else a file appended to.
  /// \throws tauex::Error invalid_argument (--access-log) when the file cannot be opened.
  explicit AccessLog(const std::string& where);
  ~AccessLog();
  AccessLog(const AccessLog&) = delete;
  AccessLog& operator=(const AccessLog&) = delete;

  void write(std::string_view peer, std::string_view method, std::string_view target, int status,
             std::size_t bytes, std::chrono::steady_clock::duration duration);

 private:
  std::FILE* out_ = nullptr;
  bool owned_ = false;
  std::mutex mutex_;
};

}  // namespace tauex::server
