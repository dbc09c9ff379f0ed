#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

namespace tauex {

/// Threads a parallel loop may use for a requested count: `threads` when positive, else every
/// hardware thread; clamped to [1, 64].
int resolveThreads(int threads);

/// Runs body(i) for every i in [0, n) on up to `threads` threads (≤ 0: all cores): the calling
/// thread and workers of one persistent, process-wide pool (started on first use, never per
/// call; an idle worker watches for the next loop for 100 µs before it sleeps, so loops in quick
/// succession do not each pay for waking it). The range is cut into fixed chunks of `grain`
/// consecutive indices, independent of the thread count, and chunks are handed out in order; so a
/// body that writes only its own slot i gives results that never depend on the thread count or on
/// which thread ran which chunk. Returns when every chunk has run. The first exception a body
/// throws stops the hand-out of further chunks and is rethrown in the caller once the chunks in
/// flight are done. Called from inside a body (nested), the loop runs serially on the calling
/// thread. Thread-safe: loops started concurrently from several threads share the pool.
/// \param grain indices per chunk (0 is taken as 1)
template <typename F>
void parallelFor(std::size_t n, int threads, F&& body, std::size_t grain = 1);

/// Long-lived threads (a server's I/O threads and job workers): besides parallelFor's pool, the
/// only threads tauex starts. Thread i of a start() runs body(i) and carries the OS name
/// "<name>-<i>" (cut to 15 characters; shown by top -H, gdb and /proc/<pid>/task/*/comm).
class WorkerThreads {
 public:
  WorkerThreads() = default;
  WorkerThreads(const std::string& name, std::size_t count,
                const std::function<void(std::size_t)>& body) {
    start(name, count, body);
  }
  /// Joins the threads.
  ~WorkerThreads() { join(); }
  WorkerThreads(const WorkerThreads&) = delete;
  WorkerThreads& operator=(const WorkerThreads&) = delete;

  /// Starts `count` more threads; thread i runs body(i) for i in [0, count).
  void start(const std::string& name, std::size_t count,
             const std::function<void(std::size_t)>& body);
  /// Waits until every thread's body has returned. Idempotent; not from one of the threads.
  void join();
  /// Threads started and not yet joined.
  std::size_t size() const { return threads_.size(); }

 private:
  std::vector<std::thread> threads_;
};

namespace detail {

/// The type-erased body of a loop over one chunk [begin, end).
using ChunkFn = void (*)(void* context, std::size_t begin, std::size_t end);

/// Runs the chunks of [0, n) through the shared pool; see parallelFor.
void runParallel(std::size_t n, int threads, std::size_t grain, ChunkFn fn, void* context);

}  // namespace detail

template <typename F>
void parallelFor(std::size_t n, int threads, F&& body, std::size_t grain) {
  using Body = std::remove_reference_t<F>;
  detail::runParallel(
      n, threads, grain,
      [](void* context, std::size_t begin, std::size_t end) {
        Body& f = *static_cast<Body*>(context);
        for (std::size_t i = begin; i < end; ++i) f(i);
      },
      const_cast<void*>(static_cast<const void*>(&body)));
}

}  // namespace tauex
