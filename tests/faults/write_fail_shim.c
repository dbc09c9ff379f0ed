/*
 * A full file system without root: an LD_PRELOAD library that makes one directory behave as if
 * its file system had run out of space, for the fault tests of `tauex serve` (tests/faults).
 *
 *   TAUEX_FULL_DIR      the directory (absolute); only files under it are affected
 *   TAUEX_FULL_TRIGGER  a file; while it exists the directory is "full"
 *
 * While full, a write that would grow a file under the directory fails with ENOSPC, as on a
 * full file system: write, pwrite/pwrite64, writev, pwritev/pwritev64 and
 * fallocate/posix_fallocate past the end of the file; a write that ends short of the limit is
 * shortened (a partial write). Rewriting bytes a file already has succeeds, as does a growing
 * ftruncate (a sparse file; tmpfs and ext4 allocate nothing for it). Space freed while full
 * comes back as on a real file system: removing a file under the directory (unlink, unlinkat,
 * remove, a rename over it) or shrinking one (ftruncate, truncate) adds its bytes to what the
 * next writes may use. Removing the trigger file makes the directory writable again and
 * forgets the freed bytes.
 *
 * These are the calls through which SQLite (its unix VFS resolves pwrite64, write, fallocate
 * and ftruncate dynamically), libstdc++'s file streams and the server's own durable writes
 * reach the kernel. glibc's stdio writes through internal calls that a preloaded library
 * cannot see; the server writes nothing under its data directory that way.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static pthread_mutex_t g_mutex = PTHREAD_MUTEX_INITIALIZER;
static char g_dir[PATH_MAX];
static size_t g_dir_len;
static const char* g_trigger;
static int g_configured = -1; /* -1 not read yet, 0 off, 1 on */
static int g_full;            /* the trigger was seen: the directory is full */
static long long g_freed;     /* bytes freed since it became full, for later writes */

#define REAL(name) real_##name
#define LOOKUP(name)                                                   \
  do {                                                                 \
    if (!REAL(name)) REAL(name) = (__typeof__(REAL(name)))dlsym(RTLD_NEXT, #name); \
  } while (0)

static ssize_t (*real_write)(int, const void*, size_t);
static ssize_t (*real_pwrite)(int, const void*, size_t, off_t);
static ssize_t (*real_pwrite64)(int, const void*, size_t, off64_t);
static ssize_t (*real_writev)(int, const struct iovec*, int);
static ssize_t (*real_pwritev)(int, const struct iovec*, int, off_t);
static ssize_t (*real_pwritev64)(int, const struct iovec*, int, off64_t);
static int (*real_fallocate)(int, int, off_t, off_t);
static int (*real_fallocate64)(int, int, off64_t, off64_t);
static int (*real_posix_fallocate)(int, off_t, off_t);
static int (*real_posix_fallocate64)(int, off64_t, off64_t);
static int (*real_ftruncate)(int, off_t);
static int (*real_ftruncate64)(int, off64_t);
static int (*real_truncate)(const char*, off_t);
static int (*real_truncate64)(const char*, off64_t);
static int (*real_unlink)(const char*);
static int (*real_unlinkat)(int, const char*, int);
static int (*real_remove)(const char*);
static int (*real_rename)(const char*, const char*);
static int (*real_renameat)(int, const char*, int, const char*);

static int configured(void) {
  if (g_configured >= 0) return g_configured;
  const char* dir = getenv("TAUEX_FULL_DIR");
  g_trigger = getenv("TAUEX_FULL_TRIGGER");
  g_configured = 0;
  if (dir && *dir && g_trigger && *g_trigger) {
    /* The directory may not exist yet; then it is taken as written (absolute). */
    if (!realpath(dir, g_dir)) snprintf(g_dir, sizeof g_dir, "%s", dir);
    g_dir_len = strlen(g_dir);
    while (g_dir_len > 1 && g_dir[g_dir_len - 1] == '/') g_dir[--g_dir_len] = '\0';
    g_configured = 1;
  }
  return g_configured;
}

/* Whether the directory is full now; notices the trigger appearing and disappearing.
   Called with g_mutex held. */
static int full_now(void) {
  struct stat st;
  const int exists = stat(g_trigger, &st) == 0;
  if (exists && !g_full) g_freed = 0;
  g_full = exists;
  return g_full;
}

static int path_is_under(const char* resolved) {
  return strncmp(resolved, g_dir, g_dir_len) == 0 &&
         (resolved[g_dir_len] == '/' || resolved[g_dir_len] == '\0');
}

static int fd_is_under(int fd) {
  char link[64], target[PATH_MAX];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, target, sizeof target - 1);
  if (n <= 0) return 0;
  target[n] = '\0';
  return path_is_under(target);
}

/* The size of a regular file under the directory that `path` (relative to `dirfd`) names and
   that removing it would free, or 0. */
static long long freed_by_removing(int dirfd, const char* path) {
  struct stat st;
  if (fstatat(dirfd, path, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode) ||
      st.st_nlink != 1) {
    return 0;
  }
  char resolved[PATH_MAX];
  if (dirfd == AT_FDCWD || path[0] == '/') {
    if (!realpath(path, resolved)) return 0;
  } else {
    char link[64], base[PATH_MAX];
    snprintf(link, sizeof link, "/proc/self/fd/%d", dirfd);
    const ssize_t n = readlink(link, base, sizeof base - 1);
    if (n <= 0) return 0;
    base[n] = '\0';
    char joined[2 * PATH_MAX + 2];
    snprintf(joined, sizeof joined, "%s/%s", base, path);
    if (!realpath(joined, resolved)) return 0;
  }
  return path_is_under(resolved) ? (long long)st.st_size : 0;
}

/* How many of `len` bytes a write at `offset` (-1: the descriptor's position, or its end with
   O_APPEND) may write: all of them unless the directory is full and they would grow the file
   past what has been freed; then the bytes up to that limit, or none unless `partial`. Takes
   the bytes by which the file grows from the freed ones. Called with g_mutex held. */
static size_t allowed_bytes(int fd, long long offset, size_t len, int partial) {
  if (len == 0 || !full_now() || !fd_is_under(fd)) return len;
  struct stat st;
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return len;
  if (offset < 0) {
    const int flags = fcntl(fd, F_GETFL);
    offset = (flags >= 0 && (flags & O_APPEND)) ? (long long)st.st_size
                                                : (long long)lseek(fd, 0, SEEK_CUR);
    if (offset < 0) return len;
  }
  const long long end = offset + (long long)len;
  if (end <= st.st_size) return len;
  const long long limit = (long long)st.st_size + g_freed;
  if (offset >= limit || (!partial && end > limit)) return 0;
  const long long allowed_end = end < limit ? end : limit;
  if (allowed_end > st.st_size) g_freed -= allowed_end - (offset > st.st_size ? offset : st.st_size);
  return (size_t)(allowed_end - offset);
}

/* Credits the bytes a shrinking truncation frees. Called with g_mutex held. */
static void note_truncate(long long old_size, long long new_size) {
  if (g_full && new_size < old_size) g_freed += old_size - new_size;
}

static size_t iov_total(const struct iovec* iov, int n) {
  size_t total = 0;
  for (int i = 0; i < n; ++i) total += iov[i].iov_len;
  return total;
}

#define GUARD_WRITE(fd, offset, len, call)                 \
  do {                                                     \
    if (!configured()) return call;                        \
    pthread_mutex_lock(&g_mutex);                          \
    const size_t allowed = allowed_bytes(fd, offset, len, 1); \
    pthread_mutex_unlock(&g_mutex);                        \
    if (allowed == 0 && (len) > 0) {                       \
      errno = ENOSPC;                                      \
      return -1;                                           \
    }                                                      \
    if (allowed < (len)) len = allowed;                    \
    return call;                                           \
  } while (0)

ssize_t write(int fd, const void* buf, size_t len) {
  LOOKUP(write);
  GUARD_WRITE(fd, -1, len, REAL(write)(fd, buf, len));
}

ssize_t pwrite(int fd, const void* buf, size_t len, off_t offset) {
  LOOKUP(pwrite);
  GUARD_WRITE(fd, (long long)offset, len, REAL(pwrite)(fd, buf, len, offset));
}

ssize_t pwrite64(int fd, const void* buf, size_t len, off64_t offset) {
  LOOKUP(pwrite64);
  GUARD_WRITE(fd, (long long)offset, len, REAL(pwrite64)(fd, buf, len, offset));
}

/* Vector writes are all or nothing: ENOSPC unless every byte fits. */
static int vector_fits(int fd, long long offset, const struct iovec* iov, int n) {
  if (!configured()) return 1;
  const size_t total = iov_total(iov, n);
  pthread_mutex_lock(&g_mutex);
  const size_t allowed = allowed_bytes(fd, offset, total, 0);
  pthread_mutex_unlock(&g_mutex);
  if (allowed < total) {
    errno = ENOSPC;
    return 0;
  }
  return 1;
}

ssize_t writev(int fd, const struct iovec* iov, int n) {
  LOOKUP(writev);
  return vector_fits(fd, -1, iov, n) ? REAL(writev)(fd, iov, n) : -1;
}

ssize_t pwritev(int fd, const struct iovec* iov, int n, off_t offset) {
  LOOKUP(pwritev);
  return vector_fits(fd, (long long)offset, iov, n) ? REAL(pwritev)(fd, iov, n, offset) : -1;
}

ssize_t pwritev64(int fd, const struct iovec* iov, int n, off64_t offset) {
  LOOKUP(pwritev64);
  return vector_fits(fd, (long long)offset, iov, n) ? REAL(pwritev64)(fd, iov, n, offset) : -1;
}

/* fallocate and posix_fallocate allocate [offset, offset + len): ENOSPC unless it all fits.
   Returns 0 when it fits, else the errno value. */
static int allocation_fits(int fd, long long offset, long long len) {
  if (!configured() || len <= 0) return 0;
  pthread_mutex_lock(&g_mutex);
  const size_t allowed = allowed_bytes(fd, offset, (size_t)len, 0);
  pthread_mutex_unlock(&g_mutex);
  return allowed < (size_t)len ? ENOSPC : 0;
}

int fallocate(int fd, int mode, off_t offset, off_t len) {
  LOOKUP(fallocate);
  const int e = allocation_fits(fd, (long long)offset, (long long)len);
  if (e) {
    errno = e;
    return -1;
  }
  return REAL(fallocate)(fd, mode, offset, len);
}

int fallocate64(int fd, int mode, off64_t offset, off64_t len) {
  LOOKUP(fallocate64);
  const int e = allocation_fits(fd, (long long)offset, (long long)len);
  if (e) {
    errno = e;
    return -1;
  }
  return REAL(fallocate64)(fd, mode, offset, len);
}

int posix_fallocate(int fd, off_t offset, off_t len) {
  LOOKUP(posix_fallocate);
  const int e = allocation_fits(fd, (long long)offset, (long long)len);
  return e ? e : REAL(posix_fallocate)(fd, offset, len);
}

int posix_fallocate64(int fd, off64_t offset, off64_t len) {
  LOOKUP(posix_fallocate64);
  const int e = allocation_fits(fd, (long long)offset, (long long)len);
  return e ? e : REAL(posix_fallocate64)(fd, offset, len);
}

/* The size of the file open on `fd` when it is under the directory and the directory is full,
   else -1. Called with g_mutex held. */
static long long size_if_tracked(int fd) {
  struct stat st;
  if (!full_now() || !fd_is_under(fd) || fstat(fd, &st) != 0) return -1;
  return (long long)st.st_size;
}

static long long size_of_path_if_tracked(const char* path) {
  char resolved[PATH_MAX];
  struct stat st;
  if (!full_now() || !realpath(path, resolved) || !path_is_under(resolved) ||
      stat(resolved, &st) != 0) {
    return -1;
  }
  return (long long)st.st_size;
}

#define GUARD_TRUNCATE(size_expr, new_size, call) \
  do {                                            \
    if (!configured()) return call;               \
    pthread_mutex_lock(&g_mutex);                 \
    const long long before = size_expr;           \
    const int rc = call;                          \
    if (rc == 0 && before >= 0) note_truncate(before, (long long)(new_size)); \
    pthread_mutex_unlock(&g_mutex);               \
    return rc;                                    \
  } while (0)

int ftruncate(int fd, off_t length) {
  LOOKUP(ftruncate);
  GUARD_TRUNCATE(size_if_tracked(fd), length, REAL(ftruncate)(fd, length));
}

int ftruncate64(int fd, off64_t length) {
  LOOKUP(ftruncate64);
  GUARD_TRUNCATE(size_if_tracked(fd), length, REAL(ftruncate64)(fd, length));
}

int truncate(const char* path, off_t length) {
  LOOKUP(truncate);
  GUARD_TRUNCATE(size_of_path_if_tracked(path), length, REAL(truncate)(path, length));
}

int truncate64(const char* path, off64_t length) {
  LOOKUP(truncate64);
  GUARD_TRUNCATE(size_of_path_if_tracked(path), length, REAL(truncate64)(path, length));
}

/* Removals: the bytes of a removed file under the directory are freed. */
#define GUARD_REMOVE(dirfd, path, call)                              \
  do {                                                               \
    if (!configured()) return call;                                  \
    pthread_mutex_lock(&g_mutex);                                    \
    const long long bytes = full_now() ? freed_by_removing(dirfd, path) : 0; \
    const int rc = call;                                             \
    if (rc == 0) g_freed += bytes;                                   \
    pthread_mutex_unlock(&g_mutex);                                  \
    return rc;                                                       \
  } while (0)

int unlink(const char* path) {
  LOOKUP(unlink);
  GUARD_REMOVE(AT_FDCWD, path, REAL(unlink)(path));
}

int unlinkat(int dirfd, const char* path, int flags) {
  LOOKUP(unlinkat);
  GUARD_REMOVE(dirfd, path, REAL(unlinkat)(dirfd, path, flags));
}

int remove(const char* path) {
  LOOKUP(remove);
  GUARD_REMOVE(AT_FDCWD, path, REAL(remove)(path));
}

/* A rename over an existing file frees the file it replaces. */
int rename(const char* from, const char* to) {
  LOOKUP(rename);
  GUARD_REMOVE(AT_FDCWD, to, REAL(rename)(from, to));
}

int renameat(int from_dir, const char* from, int to_dir, const char* to) {
  LOOKUP(renameat);
  GUARD_REMOVE(to_dir, to, REAL(renameat)(from_dir, from, to_dir, to));
}
