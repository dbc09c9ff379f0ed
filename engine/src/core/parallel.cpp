#include "tauex/core/parallel.hpp"

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <list>
#include <mutex>
#include <thread>
#include <vector>

namespace tauex {
namespace {

// True on the pool's workers and on a caller while it takes part in a loop: a loop started there
// runs serially.
thread_local bool t_inside_loop = false;

// Loops often follow each other closely (a gain search in rounds, a tree grown in batches), and
// waking a sleeping thread takes tens of microseconds: an idle worker, and a caller waiting for
// the last chunks, first watch for the change for up to this long before sleeping.
constexpr std::chrono::microseconds kSpin{100};

// Calls done() until it returns true or kSpin has passed; returns its last answer.
template <typename Done>
bool spinUntil(Done&& done) {
  const auto end = std::chrono::steady_clock::now() + kSpin;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (done()) return true;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
    if (std::chrono::steady_clock::now() >= end) return done();
  }
}

// One parallelFor call. The bookkeeping fields are guarded by the pool's mutex.
struct Job {
  std::size_t n = 0, grain = 1, chunks = 0;
  detail::ChunkFn fn = nullptr;
  void* context = nullptr;
  std::atomic<std::size_t> next{0};  // the next chunk to hand out
  std::atomic<bool> failed{false};
  std::exception_ptr error;  // the first exception (guarded by error_mutex)
  std::mutex error_mutex;
  int helpers_allowed = 0;     // pool workers that may join
  int helpers = 0;             // workers that joined
  std::atomic<int> active{0};  // workers still working on it
  std::condition_variable idle;

  bool exhausted() const { return failed.load() || next.load() >= chunks; }

  // Runs chunks until none is left.
  void work() {
    for (;;) {
      if (failed.load(std::memory_order_relaxed)) return;
      const std::size_t c = next.fetch_add(1);
      if (c >= chunks) return;
      const std::size_t begin = c * grain;
      try {
        fn(context, begin, std::min(n, begin + grain));
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed.store(true);
      }
    }
  }
};

class Pool {
 public:
  static Pool& shared() {
    static Pool pool;
    return pool;
  }

  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }

  void run(Job& job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      while (static_cast<int>(workers_.size()) < job.helpers_allowed) {
        workers_.emplace_back([this] {
          workerLoop();
        });
      }
      jobs_.push_back(&job);
      posted_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    t_inside_loop = true;
    job.work();
    t_inside_loop = false;
    spinUntil([&] {
      return job.active.load(std::memory_order_acquire) == 0;
    });
    std::unique_lock<std::mutex> lock(mutex_);
    jobs_.remove(&job);
    job.idle.wait(lock, [&] {
      return job.active == 0;
    });
  }

 private:
  Pool() = default;

  // A job with chunks left and room for one more worker, or null.
  Job* openJob() {
    for (Job* j : jobs_) {
      if (j->helpers < j->helpers_allowed && !j->exhausted()) return j;
    }
    return nullptr;
  }

  void workerLoop() {
    t_inside_loop = true;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      Job* job = openJob();
      if (job == nullptr && !stop_) {
        const std::uint64_t seen = posted_.load(std::memory_order_acquire);
        lock.unlock();
        spinUntil([&] {
          return posted_.load(std::memory_order_acquire) != seen;
        });
        lock.lock();
      }
      wake_.wait(lock, [&] {
        return stop_ || (job = openJob()) != nullptr;
      });
      if (stop_) return;
      ++job->helpers;
      ++job->active;
      lock.unlock();
      job->work();
      lock.lock();
      if (--job->active == 0) job->idle.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::list<Job*> jobs_;
  std::atomic<std::uint64_t> posted_{0};  // jobs posted so far
  std::vector<std::thread> workers_;
  bool stop_ = false;
};

}  // namespace

int resolveThreads(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(threads, 1, 64);
}

void WorkerThreads::start(const std::string& name, std::size_t count,
                          const std::function<void(std::size_t)>& body) {
  for (std::size_t i = 0; i < count; ++i) {
    threads_.emplace_back([body, i, os_name = (name + "-" + std::to_string(i)).substr(0, 15)] {
      pthread_setname_np(pthread_self(), os_name.c_str());
      body(i);
    });
  }
}

void WorkerThreads::join() {
  for (auto& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
}

namespace detail {

void runParallel(std::size_t n, int threads, std::size_t grain, ChunkFn fn, void* context) {
  if (n == 0) return;
  grain = std::max<std::size_t>(grain, 1);
  const std::size_t chunks = (n + grain - 1) / grain;
  const int t = resolveThreads(threads);
  if (t == 1 || chunks == 1 || t_inside_loop) {
    fn(context, 0, n);
    return;
  }
  Job job;
  job.n = n;
  job.grain = grain;
  job.chunks = chunks;
  job.fn = fn;
  job.context = context;
  job.helpers_allowed =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(t) - 1, chunks - 1));
  Pool::shared().run(job);
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace detail
}  // namespace tauex
