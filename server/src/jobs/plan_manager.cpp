#include "jobs/plan_manager.hpp"

#include <string>
#include <utility>

#include "http/problem.hpp"

namespace tauex::server {

PlanManager::PlanManager(std::vector<int> cpus, std::size_t max_plans)
    : max_plans_(max_plans), pool_(1, std::move(cpus)) {}

PlanManager::~PlanManager() {
  stop();
}

void PlanManager::submit(std::function<HttpResponse(const CancelToken& cancel)> compute,
                         std::function<void(HttpResponse)> reply) {
  if (stopping_) throw HttpError(503, "shutting_down", "the server is shutting down");
  if (in_flight_.fetch_add(1) >= max_plans_) {
    in_flight_.fetch_sub(1);
    throw HttpError(
        429, "too_many_plans",
        "at most " + std::to_string(max_plans_) + " plans are computed at once; retry in a moment")
        .withHeader("Retry-After", "1");
  }
  pool_.submit([this, compute = std::move(compute), reply = std::move(reply)] {
    HttpResponse res = compute(cancel_);
    in_flight_.fetch_sub(1);
    reply(std::move(res));
  });
}

void PlanManager::stop() {
  if (stopping_.exchange(true)) return;
  cancel_.cancel();
  pool_.stop();
}

}  // namespace tauex::server
