#include "pool/job_pool.hpp"

#include <iostream>

#include "pool/cpu_affinity.hpp"

namespace tauex::server {

JobPool::JobPool(std::size_t workers, std::vector<int> cpus)
    : threads_("tauex-job", workers, [this, cpus](std::size_t) {
        if (!pinCurrentThread(cpus)) {
          std::cerr << "tauex serve: could not restrict a worker to its CPUs; it runs anywhere\n";
        }
        work();
      }) {}

JobPool::~JobPool() {
  stop();
}

void JobPool::submit(std::function<void()> job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    jobs_.push_back(std::move(job));
  }
  cv_.notify_one();
}

void JobPool::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  threads_.join();
}

void JobPool::work() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] {
        return stopping_ || !jobs_.empty();
      });
      if (jobs_.empty()) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    // A job records its own failures; one that escapes is logged, and the worker goes on.
    try {
      job();
    } catch (const std::exception& e) {
      std::cerr << "tauex serve: a job failed: " << e.what() << "\n";
    } catch (...) {
      std::cerr << "tauex serve: a job failed with an unknown exception\n";
    }
  }
}

}  // namespace tauex::server
