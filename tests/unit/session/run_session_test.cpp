#include "tauex/session/run_session.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "tauex/io/event_json.hpp"
#include "testing/exploration_fixtures.hpp"
#include "testing/matchers.hpp"

namespace tauex::session {
namespace {

class RunSessionTest : public ::testing::Test {
 protected:
  io::Catalog catalog_ = io::Catalog::load(tauex::testing::scenesDir());

  RunSetup setup(long long max_iterations) const {
    RunSetup st = tauex::testing::explorationSetup(
        catalog_, std::make_shared<const geometry::Scene>(tauex::testing::tinyRoomScene(catalog_)),
        "exp_tau_rrt_star", 1);
    st.request.params.setNumber("max_iterations", static_cast<double>(max_iterations));
    return st;
  }
};

// An iteration's move: the plan is emitted with the current step, executed and sensed, and
// counted as a completed step of the Finished event.
TEST_F(RunSessionTest, ExecuteEmitsThePlanOfTheCurrentStepAndCountsIt) {
  RunSession run(setup(10));
  tauex::testing::RecordingSink rec;
  run.bind(rec, nullptr);
  run.beginSingleStep();
  EXPECT_EQ(run.step(), 1);
  VecX b = run.q();
  b[1] -= 0.3;
  PlanChosen plan;
  plan.path = {run.q(), b};
  plan.predicted_gain = 0.25;
  EXPECT_EQ(run.execute(plan), std::nullopt);
  EXPECT_NEAR((run.q() - b).norm(), 0.0, 1e-3);
  const Finished fin = run.finish(StopReason::kCompleted);

  const auto plans = rec.all<PlanChosen>();
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0].step, 1);
  const auto scans = rec.all<ScanApplied>();
  ASSERT_GE(scans.size(), 2u);
  EXPECT_EQ(scans.front().step, 0);
  EXPECT_EQ(scans.back().step, 1);
  EXPECT_DOUBLE_EQ(scans.back().predicted_gain, 0.25);  // the prediction was for the path's end
  EXPECT_EQ(fin.steps, 1);
  EXPECT_EQ(fin.scans, static_cast<int>(scans.size()));
  EXPECT_GT(fin.energy, 0.0);
  EXPECT_TRUE(std::holds_alternative<Finished>(rec.events.back()));
}

// The loop: one sensing where the robot stands, then one iteration per step from a valid root,
// until "max_iterations" are used up.
TEST_F(RunSessionTest, RunIterationsRunsEachStepFromAValidRootUntilTheLimit) {
  RunSession run(setup(3));
  tauex::testing::RecordingSink rec;
  run.bind(rec, nullptr);
  std::vector<int> steps;
  const Finished fin =
      run.runIterations([&](const std::shared_ptr<const MapValidityChecker>& checker,
                            const VecX& q0) -> std::optional<Finished> {
        EXPECT_TRUE(checker->isValid(q0));
        EXPECT_EQ(q0, run.q());
        steps.push_back(run.step());
        return std::nullopt;
      });
  EXPECT_EQ(steps, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(fin.reason, StopReason::kMaxIterations);
  EXPECT_EQ(fin.steps, 0);
  EXPECT_EQ(fin.scans, 1);
  ASSERT_EQ(rec.all<ScanApplied>().size(), 1u);
}

// What an iteration returns ends the run; a canceled run ends before its first iteration.
TEST_F(RunSessionTest, AnIterationOrACancellationEndsTheRun) {
  RunSession run(setup(10));
  tauex::testing::RecordingSink rec;
  run.bind(rec, nullptr);
  int calls = 0;
  Finished fin =
      run.runIterations([&](const std::shared_ptr<const MapValidityChecker>&, const VecX&) {
        ++calls;
        return std::optional<Finished>(run.finish(StopReason::kNoInformativeConfiguration));
      });
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(fin.reason, StopReason::kNoInformativeConfiguration);

  RunSession canceled(setup(10));
  CancelToken cancel;
  cancel.cancel();
  canceled.bind(rec, &cancel);
  fin = canceled.runIterations([&](const std::shared_ptr<const MapValidityChecker>&, const VecX&) {
    ++calls;
    return std::optional<Finished>();
  });
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(fin.reason, StopReason::kCanceled);
}

// A mid-path budget stops the motion where it is reached and senses there.
TEST_F(RunSessionTest, AnEnergyBudgetStopsThePathMidway) {
  RunSetup st = setup(10);
  st.request.budget.energy_max = 1.0;
  RunSession run(st);
  tauex::testing::RecordingSink rec;
  run.bind(rec, nullptr);
  run.beginSingleStep();
  VecX b = run.q();
  b[1] -= 1.0;
  PlanChosen plan;
  plan.path = {run.q(), b};
  EXPECT_EQ(run.execute(plan), StopReason::kEnergyBudget);
  EXPECT_GT((run.q() - b).norm(), 0.1);
  const Finished fin = run.finish(StopReason::kEnergyBudget);
  EXPECT_GE(fin.energy, 1.0);
  EXPECT_EQ(rec.all<ScanApplied>().back().energy, fin.energy);
}

// On two threads the scans due during a motion are taken while it is simulated, and the others
// read and march their rays on both threads: the same events, byte for byte, as on one thread
// and as on two with either off, for a path run to its end and for one stopped midway by the
// energy budget.
TEST_F(RunSessionTest, SensingDuringTheMotionEmitsTheSameEvents) {
  for (const double energy_max : {std::numeric_limits<double>::infinity(), 40.0}) {
    std::vector<std::string> reference;
    for (const auto& [threads, during, scans_on_threads] : {std::tuple{1, true, true},
                                                            {2, true, true},
                                                            {2, false, true},
                                                            {2, true, false},
                                                            {2, false, false}}) {
      SCOPED_TRACE(std::to_string(threads) + " threads, during " + std::to_string(during) +
                   ", scans on threads " + std::to_string(scans_on_threads) + ", energy_max " +
                   std::to_string(energy_max));
      RunSession::setScansOnThreads(scans_on_threads);
      RunSetup st = setup(10);
      st.request.params.setNumber("sense_step", 0.15);
      st.request.budget.energy_max = energy_max;
      st.threads = threads;
      RunSession::setSensingDuringMotion(during);
      RunSession run(st);
      tauex::testing::RecordingSink rec;
      run.bind(rec, nullptr);
      run.beginSingleStep();
      VecX a = run.q(), b = run.q();
      a[0] += 0.4;
      a[3] -= 0.3;
      b[1] -= 0.5;
      PlanChosen plan;
      plan.path = {run.q(), a, b};
      plan.predicted_gain = 0.25;
      const std::optional<StopReason> stop = run.execute(plan);
      RunSession::setSensingDuringMotion(true);
      RunSession::setScansOnThreads(true);
      EXPECT_EQ(stop.has_value(), std::isfinite(energy_max));
      run.finish(stop.value_or(StopReason::kNoInformativeConfiguration));
      std::vector<std::string> dumped;
      for (const auto& e : rec.events) dumped.push_back(io::eventToJson(e).dump());
      EXPECT_GT(rec.all<ScanApplied>().size(), 4u);
      if (reference.empty()) {
        reference = dumped;
        continue;
      }
      ASSERT_EQ(dumped.size(), reference.size());
      for (std::size_t i = 0; i < dumped.size(); ++i) EXPECT_EQ(dumped[i], reference[i]) << i;
    }
  }
}

}  // namespace
}  // namespace tauex::session
