#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

#include "http/router.hpp"
#include "pool/job_pool.hpp"
#include "tauex/core/cancel.hpp"

namespace tauex::server {

/// The plan workers: motion plans (POST /api/v1/plans) run on their own JobPool, at most
/// `max_plans` queued or computing at once. Thread-safe.
class PlanManager {
 public:
  /// \param workers threads (at least one), placed on `cpus` (empty: anywhere).
  PlanManager(std::size_t workers, std::vector<int> cpus, std::size_t max_plans);
  ~PlanManager();
  PlanManager(const PlanManager&) = delete;
  PlanManager& operator=(const PlanManager&) = delete;

  /// Queues compute(cancel) on a plan worker, then reply(its response); `cancel` is canceled by
  /// stop(). The plan no longer counts as in flight when reply is called, so a client may send
  /// the next one as soon as it has the answer.
  /// \throws HttpError 503 shutting_down after stop(), 429 too_many_plans (Retry-After: 1) when
  ///         max_plans plans are queued or computing.
  void submit(std::function<HttpResponse(const CancelToken& cancel)> compute,
              std::function<void(HttpResponse)> reply);

  /// Refuses further plans, cancels the ones in flight and joins the workers. Idempotent.
  void stop();

 private:
  std::size_t max_plans_;
  std::atomic<std::size_t> in_flight_{0};
  std::atomic<bool> stopping_{false};
  CancelToken cancel_;
  JobPool pool_;
};

}  // namespace tauex::server
