#include "tauex/core/events.hpp"

#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace tauex {
namespace {

const StopReason kAllReasons[] = {StopReason::kNoInformativeConfiguration,
                                  StopReason::kEnergyBudget,
                                  StopReason::kTimeBudget,
                                  StopReason::kMaxIterations,
                                  StopReason::kCanceled,
                                  StopReason::kNoValidStart,
                                  StopReason::kCompleted,
                                  StopReason::kFailed};

const RunStatus kAllStatuses[] = {RunStatus::kQueued,    RunStatus::kRunning,
                                  RunStatus::kSucceeded, RunStatus::kFailed,
                                  RunStatus::kCanceled,  RunStatus::kInterrupted};

TEST(StopReason, NamesAreDistinct) {
  std::set<std::string> names;
  for (StopReason r : kAllReasons) {
    const std::string name = stopReasonName(r);
    EXPECT_TRUE(names.insert(name).second) << name;
    std::ostringstream out;
    out << r;
    EXPECT_EQ(out.str(), name);
  }
  // The names files, the API and the stream carry.
  EXPECT_STREQ(stopReasonName(StopReason::kNoInformativeConfiguration),
               "no_informative_configuration");
  EXPECT_STREQ(stopReasonName(StopReason::kMaxIterations), "max_iterations");
}

TEST(RunStatus, NamesParseBackAndTerminalOnesAreTheEnded) {
  std::set<std::string> names;
  for (RunStatus s : kAllStatuses) {
    const std::string name = runStatusName(s);
    EXPECT_TRUE(names.insert(name).second) << name;
    EXPECT_EQ(parseRunStatus(name), s) << name;
  }
  EXPECT_EQ(parseRunStatus("done"), std::nullopt);
  EXPECT_FALSE(isTerminal(RunStatus::kQueued));
  EXPECT_FALSE(isTerminal(RunStatus::kRunning));
  for (RunStatus s :
       {RunStatus::kSucceeded, RunStatus::kFailed, RunStatus::kCanceled, RunStatus::kInterrupted}) {
    EXPECT_TRUE(isTerminal(s)) << s;
  }
}

TEST(RunStatus, OfAStopReason) {
  EXPECT_EQ(statusOf(StopReason::kCanceled), RunStatus::kCanceled);
  EXPECT_EQ(statusOf(StopReason::kFailed), RunStatus::kFailed);
  EXPECT_EQ(statusOf(StopReason::kNoValidStart), RunStatus::kFailed);
  for (StopReason r :
       {StopReason::kNoInformativeConfiguration, StopReason::kEnergyBudget, StopReason::kTimeBudget,
        StopReason::kMaxIterations, StopReason::kCompleted}) {
    EXPECT_EQ(statusOf(r), RunStatus::kSucceeded) << r;
  }
}

}  // namespace
}  // namespace tauex
