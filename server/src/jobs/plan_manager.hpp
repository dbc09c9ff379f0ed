#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

#include "http/router.hpp"
#include "pool/job_pool.hpp"
#include "tauex/core/cancel.hpp"

namespace tauex::server {

/// The plan worker: motion plans (POST /api/v1/plans) run one at a time on its own JobPool, at
/// most `max_plans` queued or computing at once. Thread-safe.
class PlanManager {
 public:
  /// \param cpus where the worker thread runs (empty: anywhere).
  PlanManager(std::vector<int> cpus, std::size_t max_plans);
  ~PlanManager();
  PlanManager(const PlanManager&) = delete;
  PlanManager& operator=(const PlanManager&) = delete;

  /// Queues compute(cancel) on the plan worker, then reply(its response); `cancel` is canceled by
  /// stop(). The plan no longer counts as in flight when reply is called, so a client may send
  /// the next one as soon as it has the answer.
  /// \throws HttpError 503 shutting_down after stop(), 429 too_many_plans (Retry-After: 1) when
  ///         max_plans plans are queued or computing.
  void submit(std::function<HttpResponse(const CancelToken& cancel)> compute,
              std::function<void(HttpResponse)> reply);

  /// Refuses further plans, cancels the ones in flight and joins the worker. Idempotent.
  void stop();

 private:
  std::size_t max_plans_;
  std::atomic<std::size_t> in_flight_{0};
  std::atomic<bool> stopping_{false};
  CancelToken cancel_;
  JobPool pool_;
};

}  // namespace tauex::server
