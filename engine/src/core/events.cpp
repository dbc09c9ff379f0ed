#include "tauex/core/events.hpp"

#include <array>
#include <ostream>
#include <utility>

namespace tauex {
namespace {

constexpr std::array<std::pair<StopReason, const char*>, 8> kStopReasons = {{
    {StopReason::kNoInformativeConfiguration, "no_informative_configuration"},
    {StopReason::kEnergyBudget, "energy_budget"},
    {StopReason::kTimeBudget, "time_budget"},
    {StopReason::kMaxIterations, "max_iterations"},
    {StopReason::kCanceled, "canceled"},
    {StopReason::kNoValidStart, "no_valid_start"},
    {StopReason::kCompleted, "completed"},
    {StopReason::kFailed, "failed"},
}};

constexpr std::array<std::pair<RunStatus, const char*>, 6> kRunStatuses = {{
    {RunStatus::kQueued, "queued"},
    {RunStatus::kRunning, "running"},
    {RunStatus::kSucceeded, "succeeded"},
    {RunStatus::kFailed, "failed"},
    {RunStatus::kCanceled, "canceled"},
    {RunStatus::kInterrupted, "interrupted"},
}};

template <typename Enum, std::size_t N>
const char* nameIn(const std::array<std::pair<Enum, const char*>, N>& table, Enum value) {
  for (const auto& [v, name] : table) {
    if (v == value) return name;
  }
  return "unknown";
}

}  // namespace

const char* stopReasonName(StopReason reason) {
  return nameIn(kStopReasons, reason);
}

std::ostream& operator<<(std::ostream& out, StopReason reason) {
  return out << stopReasonName(reason);
}

const char* runStatusName(RunStatus status) {
  return nameIn(kRunStatuses, status);
}

std::optional<RunStatus> parseRunStatus(std::string_view name) {
  for (const auto& [status, status_name] : kRunStatuses) {
    if (name == status_name) return status;
  }
  return std::nullopt;
}

std::ostream& operator<<(std::ostream& out, RunStatus status) {
  return out << runStatusName(status);
}

bool isTerminal(RunStatus status) {
  return status != RunStatus::kQueued && status != RunStatus::kRunning;
}

RunStatus statusOf(StopReason reason) {
  switch (reason) {
    case StopReason::kCanceled: return RunStatus::kCanceled;
    case StopReason::kFailed:
    case StopReason::kNoValidStart: return RunStatus::kFailed;
    default: return RunStatus::kSucceeded;
  }
}

}  // namespace tauex
