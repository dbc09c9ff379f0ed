#include "tauex/planning/planner.hpp"

#include <chrono>
#include <cmath>

#include "tauex/core/error.hpp"
#include "tauex/planning/prm.hpp"
#include "tauex/planning/rrt.hpp"

namespace tauex::planning {

namespace {

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void checkSettings(const PlannerSettings& s) {
  const auto check = [](bool ok, const char* name, const std::string& what) {
    TAUEX_CHECK(ok, ErrorCode::kInvalidParameter, std::string("params.") + name, what);
  };
  check(s.step > 0 && std::isfinite(s.step), "step", "must be a positive length [rad]");
  check(s.goal_radius >= 0 && std::isfinite(s.goal_radius), "goal_radius",
        "must be a finite length ≥ 0 [rad]");
  check(s.goal_bias >= 0 && s.goal_bias <= 1, "goal_bias", "must lie in [0, 1]");
  check(s.iterations >= 0, "iterations", "must be ≥ 0");
  check(s.time_limit > 0, "time_limit", "must be positive [s]");
  check(s.rewire_factor > 0 && std::isfinite(s.rewire_factor), "rewire_factor", "must be positive");
  check(s.neighbors >= 1, "neighbors", "must be ≥ 1");
}

}  // namespace

const char* planStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved: return "solved";
    case PlanStatus::kNoPath: return "no_path";
    case PlanStatus::kInvalidStart: return "invalid_start";
    case PlanStatus::kInvalidGoal: return "invalid_goal";
    case PlanStatus::kCanceled: return "canceled";
  }
  return "unknown";
}

Planner::Planner(std::shared_ptr<const ValidityChecker> checker,
                 std::shared_ptr<const cost::EdgeCost> cost, VecX lower, VecX upper,
                 PlannerSettings settings)
    : checker_(std::move(checker)),
      cost_(std::move(cost)),
      lower_(std::move(lower)),
      upper_(std::move(upper)),
      settings_(settings) {
  TAUEX_CHECK(checker_ != nullptr, ErrorCode::kInvalidArgument, "checker",
              "a planner needs a validity checker");
  TAUEX_CHECK(cost_ != nullptr, ErrorCode::kInvalidArgument, "cost", "a planner needs a cost");
  TAUEX_CHECK(lower_.size() >= 1 && lower_.size() == upper_.size(), ErrorCode::kInvalidArgument,
              "bounds", "lower and upper bounds must have the same, positive size");
  TAUEX_CHECK((lower_.array() < upper_.array()).all() && lower_.allFinite() && upper_.allFinite(),
              ErrorCode::kInvalidArgument, "bounds", "every lower bound must be below its upper");
  checkSettings(settings_);
}

PlanResult Planner::solve(const VecX& start, const VecX& goal, Rng& rng,
                          const CancelToken* cancel) {
  TAUEX_CHECK(start.size() == dimension(), ErrorCode::kInvalidArgument, "start",
              "expected " + std::to_string(dimension()) + " joint values");
  TAUEX_CHECK(goal.size() == dimension(), ErrorCode::kInvalidArgument, "goal",
              "expected " + std::to_string(dimension()) + " joint values");
  start_time_s_ = nowSeconds();
  PlanResult result;
  if (!checker_->isValid(start)) {
    result.status = PlanStatus::kInvalidStart;
  } else if (!checker_->isValid(goal)) {
    result.status = PlanStatus::kInvalidGoal;
  } else {
    doSolve(start, goal, rng, cancel, result);
  }
  result.planning_time_s = nowSeconds() - start_time_s_;
  return result;
}

VecX Planner::sampleUniform(Rng& rng) const {
  return rng.uniform(lower_, upper_);
}

VecX Planner::steer(const VecX& from, const VecX& to) const {
  const double d = (to - from).norm();
  if (d <= settings_.step) return to;
  return from + (to - from) * (settings_.step / d);
}

bool Planner::shouldStop(long long iteration, const CancelToken* cancel) const {
  if (iteration >= settings_.iterations) return true;
  if (cancel != nullptr && cancel->canceled()) return true;
  if (std::isfinite(settings_.time_limit) && nowSeconds() - start_time_s_ >= settings_.time_limit) {
    return true;
  }
  return false;
}

void Planner::markStart() {
  start_time_s_ = nowSeconds();
}

std::vector<ParamSpec> plannerParamSpecs(const std::string& planner) {
  const PlannerSettings d;
  std::vector<ParamSpec> specs = {
      ParamSpec::real("step", d.step, 0.01, 3.0,
                      "extension step: the longest edge a tree grows by (same for every planner "
                      "compared)",
                      "rad"),
      ParamSpec::real("goal_radius", d.goal_radius, 0.0, 3.0,
                      "radius of the goal region around the goal configuration", "rad"),
      ParamSpec::integer("iterations", d.iterations, 1, 10000000, "iteration limit (samples)"),
      ParamSpec::real("time_limit", 600.0, 0.001, 86400.0, "wall-clock limit of one query", "s"),
  };
  if (planner == "rrt" || planner == "rrt_star") {
    specs.push_back(ParamSpec::real("goal_bias", d.goal_bias, 0.0, 1.0,
                                    "probability of sampling the goal configuration"));
  }
  if (planner == "rrt_star") {
    specs.push_back(ParamSpec::real("rewire_factor", d.rewire_factor, 0.1, 10.0,
                                    "γ of the r-disc neighbourhood in units of the "
                                    "Karaman–Frazzoli bound"));
    specs.push_back(
        ParamSpec::boolean("stop_at_first", d.stop_at_first, "stop at the first path found"));
  } else if (planner == "prm") {
    specs.push_back(ParamSpec::integer("neighbors", d.neighbors, 1, 100,
                                       "nearest milestones each new milestone is connected to"));
    specs.push_back(ParamSpec::boolean("stop_at_first", true,
                                       "stop adding milestones once start and goal connect"));
  } else if (planner != "rrt") {
    throw Error(ErrorCode::kUnknownAlgorithm, "planner",
                "unknown planner '" + planner + "' (rrt, rrt_star, prm)");
  }
  return specs;
}

PlannerSettings plannerSettings(const std::string& planner, const ParamSet& params) {
  PlannerSettings s;
  s.step = params.getDouble("step");
  s.goal_radius = params.getDouble("goal_radius");
  s.iterations = params.getInt("iterations");
  s.time_limit = params.getDouble("time_limit");
  if (params.has("goal_bias")) s.goal_bias = params.getDouble("goal_bias");
  if (params.has("rewire_factor")) s.rewire_factor = params.getDouble("rewire_factor");
  if (params.has("stop_at_first")) s.stop_at_first = params.getBool("stop_at_first");
  if (params.has("neighbors")) s.neighbors = static_cast<int>(params.getInt("neighbors"));
  if (planner == "rrt") s.stop_at_first = true;
  return s;
}

std::unique_ptr<Planner> makePlanner(const std::string& name,
                                     std::shared_ptr<const ValidityChecker> checker,
                                     std::shared_ptr<const cost::EdgeCost> cost, VecX lower,
                                     VecX upper, PlannerSettings settings) {
  if (name == "rrt") {
    return std::make_unique<Rrt>(std::move(checker), std::move(cost), std::move(lower),
                                 std::move(upper), settings);
  }
  if (name == "rrt_star") {
    return std::make_unique<RrtStar>(std::move(checker), std::move(cost), std::move(lower),
                                     std::move(upper), settings);
  }
  if (name == "prm") {
    return std::make_unique<Prm>(std::move(checker), std::move(cost), std::move(lower),
                                 std::move(upper), settings);
  }
  throw Error(ErrorCode::kUnknownAlgorithm, "planner",
              "unknown planner '" + name + "' (rrt, rrt_star, prm)");
}

}  // namespace tauex::planning
