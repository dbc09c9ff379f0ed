#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <vector>

#include "tauex/core/parallel.hpp"

namespace tauex::server {

/// A fixed set of worker threads that execute jobs in submission order. Engine work (runs,
/// scene validation, volume computation) happens here, never on the I/O threads.
class JobPool {
 public:
  /// Workers restricted to `cpus` (pinCurrentThread; empty: wherever the OS puts them).
  explicit JobPool(std::size_t workers, std::vector<int> cpus = {});
  ~JobPool();
  JobPool(const JobPool&) = delete;
  JobPool& operator=(const JobPool&) = delete;

  /// Queues a job; jobs submitted after stop() are dropped. An exception that escapes a job
  /// is logged to stderr and the worker takes the next job.
  void submit(std::function<void()> job);
  /// Lets queued and running jobs finish, then joins the workers. Idempotent.
  void stop();

 private:
  void work();

  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  WorkerThreads threads_;  ///< last: its threads use the members above
};

}  // namespace tauex::server
