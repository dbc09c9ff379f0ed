#pragma once

#include <atomic>

namespace tauex {

/// A cooperative cancellation flag shared between whoever runs a job and whoever may stop it.
/// Long loops poll `canceled()` once per step or iteration.
class CancelToken {
 public:
  void cancel() { canceled_.store(true, std::memory_order_relaxed); }
  bool canceled() const { return canceled_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> canceled_{false};
};

}  // namespace tauex
