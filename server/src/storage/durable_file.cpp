#include "storage/durable_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace tauex::server {

StorageError::StorageError(std::string where, const std::string& detail, bool full)
    : Error(ErrorCode::kIoError, std::move(where), detail), full_(full) {}

bool isStorageFullErrno(int errno_value) {
  return errno_value == ENOSPC || errno_value == EDQUOT;
}

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int errno_value) {
  throw StorageError(path, what + ": " + std::strerror(errno_value),
                     isStorageFullErrno(errno_value));
}

/// Closes a descriptor on scope exit.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

void writeFileDurably(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  // A step that fails removes the temporary file (which frees its space) and throws.
  const auto abandon = [&](const char* what) {
    const int e = errno;
    ::unlink(tmp.c_str());
    fail(path, what, e);
  };
  {
    Descriptor file;
    file.fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (file.fd < 0) fail(path, "cannot open for writing", errno);
    std::size_t written = 0;
    while (written < bytes.size()) {
      const ssize_t n = ::write(file.fd, bytes.data() + written, bytes.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) abandon("write failed");
      written += static_cast<std::size_t>(n);
    }
    if (::fsync(file.fd) != 0) abandon("fsync failed");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) abandon("cannot rename the temporary file");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  Descriptor directory;
  directory.fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory.fd >= 0) (void)::fsync(directory.fd);
}

}  // namespace tauex::server
