#include "plan/motion_plan.hpp"

#include "tauex/core/error.hpp"
#include "tauex/core/random.hpp"
#include "tauex/cost/energy.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/io/json_util.hpp"
#include "tauex/planning/planner.hpp"
#include "tauex/planning/scene_validity_checker.hpp"

namespace tauex::server {

namespace {

constexpr int kRandomAttempts = 100000;

VecX randomValid(const planning::ValidityChecker& checker, const robot::RobotModel& model,
                 Rng& rng) {
  for (int attempt = 0; attempt < kRandomAttempts; ++attempt) {
    const VecX q = rng.uniform(model.lowerLimits(), model.upperLimits());
    if (checker.isValid(q)) return q;
  }
  throw Error(ErrorCode::kInvalidScenario, "scene", "found no valid configuration to plan from");
}

std::string linkName(const robot::RobotModel& model, int joint) {
  return joint >= 0 ? model.joints()[static_cast<std::size_t>(joint)].link_name : "a link";
}

/// What a collision report says, e.g. "link forearm touches obstacles[2]".
std::string describeCollision(const robot::RobotModel& model,
                              const geometry::CollisionReport& report) {
  const std::string link = "link " + linkName(model, report.link);
  switch (report.kind) {
    case geometry::ContactKind::kWorkspace: return link + " leaves the workspace";
    case geometry::ContactKind::kSelf:
      return link + " touches link " + linkName(model, report.other);
    case geometry::ContactKind::kObstacle:
      return link + " touches obstacles[" + std::to_string(report.other) + "]";
    case geometry::ContactKind::kNone: break;
  }
  return "no collision";
}

void checkConfiguration(const robot::RobotModel& model, const geometry::SceneCollision& collision,
                        const VecX& q, const std::string& where) {
  model.checkConfiguration(q, where, ErrorCode::kInvalidScenario);
  const geometry::CollisionReport report = collision.check(q);
  TAUEX_CHECK(!report.collision(), ErrorCode::kInvalidScenario, where,
              "the robot is in collision there: " + describeCollision(model, report));
}

}  // namespace

MotionPlanQuery makeMotionPlanQuery(std::shared_ptr<const robot::RobotModel> robot,
                                    std::shared_ptr<const geometry::Scene> scene,
                                    const std::string& planner, const std::string& cost) {
  MotionPlanQuery q;
  q.robot = std::move(robot);
  q.scene = std::move(scene);
  q.planner = planner;
  q.cost = cost;
  q.params = ParamSet(planning::plannerParamSpecs(planner));
  return q;
}

MotionPlan planMotion(const MotionPlanQuery& query, const CancelToken* cancel) {
  const robot::RobotModel& model = *query.robot;
  TAUEX_CHECK(query.speed > 0, ErrorCode::kInvalidScenario, "speed", "must be positive [rad/s]");
  auto checker = std::make_shared<planning::SceneValidityChecker>(query.robot, query.scene);
  if (query.start) checkConfiguration(model, checker->collision(), *query.start, "start");
  if (query.goal) checkConfiguration(model, checker->collision(), *query.goal, "goal");

  const std::shared_ptr<const cost::EdgeCost> cost = cost::makeCost(query.cost, query.robot);
  MotionPlan plan;
  Rng pair_rng = Rng(query.seed).split(1);
  plan.start = query.start ? *query.start : randomValid(*checker, model, pair_rng);
  plan.goal = query.goal ? *query.goal : randomValid(*checker, model, pair_rng);

  auto planner =
      planning::makePlanner(query.planner, checker, cost, model.lowerLimits(), model.upperLimits(),
                            planning::plannerSettings(query.planner, query.params));
  Rng rng(query.seed);
  plan.result = planner->solve(plan.start, plan.goal, rng, cancel);
  const planning::PlanResult& r = plan.result;
  if (!r.found()) return plan;
  MotionPlan::Scores scores;
  scores.ista = cost::pathCost(*cost::makeCost("ista", query.robot), r.path);
  scores.ed = cost::pathCost(*cost::makeCost("ed", query.robot), r.path);
  if (r.path.size() >= 2) {
    cost::ExecutionOptions options;
    options.speed = query.speed;
    options.record_every = 0;
    const cost::ExecutionResult e = cost::executePath(model, r.path, options);
    scores.energy = e.energy;
    scores.admissible = e.admissible;
    scores.duration_s = e.duration;
  }
  plan.scores = scores;
  return plan;
}

nlohmann::json motionPlanJson(const MotionPlanQuery& query, const MotionPlan& plan) {
  const planning::PlanResult& r = plan.result;
  nlohmann::json out = {{"found", r.found()},
                        {"status", planning::planStatusName(r.status)},
                        {"planner", query.planner},
                        {"cost", query.cost},
                        {"robot", query.robot->id()},
                        {"scene", query.scene->id},
                        {"seed", query.seed},
                        {"start", io::toJson(plan.start)},
                        {"goal", io::toJson(plan.goal)},
                        {"iterations", r.iterations},
                        {"planning_time_s", r.planning_time_s},
                        {"tree_size", r.tree_size},
                        {"speed", query.speed},
                        {"path", io::toJson(r.path)},
                        {"ista", nullptr},
                        {"ed", nullptr},
                        {"energy", nullptr}};
  if (!plan.scores) return out;
  out["planner_cost"] = r.cost;
  out["ista"] = plan.scores->ista;
  out["ed"] = plan.scores->ed;
  out["energy"] = plan.scores->energy;
  out["admissible"] = plan.scores->admissible;
  out["duration_s"] = plan.scores->duration_s;
  return out;
}

}  // namespace tauex::server
