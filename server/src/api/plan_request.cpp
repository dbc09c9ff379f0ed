#include "api/plan_request.hpp"

#include <cassert>
#include <cmath>
#include <sstream>

#include "tauex/core/error.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/run_request_io.hpp"

namespace tauex::server {

namespace {

constexpr auto kBad = ErrorCode::kInvalidScenario;

/// Top-level keys that set planner parameters (the rest go through "params").
constexpr const char* kTopLevelSettings[] = {"iterations", "step", "goal_radius", "time_limit"};

VecX configuration(io::JsonReader& r, const std::string& key, const robot::RobotModel& model) {
  const std::vector<double> values = r.numbers(key);
  TAUEX_CHECK(static_cast<int>(values.size()) == model.dof(), kBad, key,
              "expected " + std::to_string(model.dof()) + " joint values [rad], got " +
                  std::to_string(values.size()));
  const VecX q = Eigen::Map<const VecX>(values.data(), model.dof());
  model.checkConfiguration(q, key, kBad);
  return q;
}

std::string formatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// Sets a planner setting given at the top level of the body, checked against its declaration
/// as ParamSet checks "params.<name>", the error naming `key` itself.
void setTopLevel(ParamSet& params, const std::string& key, double value) {
  const ParamSpec* spec = params.find(key);
  assert(spec != nullptr && spec->type != ParamType::kString);
  const bool integral = spec->type == ParamType::kInt;
  TAUEX_CHECK(std::isfinite(value) && (!integral || value == std::floor(value)),
              ErrorCode::kInvalidParameter, key,
              integral ? "expected an integer" : "expected a finite number");
  TAUEX_CHECK(value >= spec->min && value <= spec->max, ErrorCode::kInvalidParameter, key,
              "must be within [" + formatNumber(spec->min) + ", " + formatNumber(spec->max) + "]");
  params.setNumber(key, value);
}

}  // namespace

MotionPlanQuery planQueryFromJson(const nlohmann::json& body, const SceneLibrary& library,
                                  long long max_iterations) {
  io::JsonReader r(body, "", kBad);
  const std::string scene_id = r.string("scene");
  const std::string robot_id = r.string("robot", "");
  const std::string planner = r.string("planner", "rrt_star");
  const std::string cost = r.string("cost", "ista");
  const long long seed = r.integer("seed", 1);
  const double speed = r.number("speed", 0.8);
  TAUEX_CHECK(seed >= 0, kBad, "seed", "must be a non-negative integer");
  TAUEX_CHECK(std::isfinite(speed) && speed > 0, kBad, "speed",
              "must be a positive average joint speed [rad/s]");
  TAUEX_CHECK(cost == "ista" || cost == "ed", ErrorCode::kUnknownAlgorithm, "cost",
              "unknown cost '" + cost + "' (ed, ista)");

  const io::SceneEntry scene = library.scene(scene_id);
  const std::string robot_name = robot_id.empty() ? scene.scene->robot : robot_id;
  const auto robot = library.robot(robot_name);
  TAUEX_CHECK(robot_name == scene.scene->robot, kBad, "robot",
              "scene '" + scene_id + "' is made for robot '" + scene.scene->robot + "'");

  MotionPlanQuery query = makeMotionPlanQuery(robot, scene.scene, planner, cost);
  query.seed = static_cast<std::uint64_t>(seed);
  query.speed = speed;
  if (r.given("start")) query.start = configuration(r, "start", *robot);
  if (r.given("goal")) query.goal = configuration(r, "goal", *robot);

  nlohmann::json settings = nlohmann::json::object();
  if (r.given("params")) {
    settings = r.raw("params");
    TAUEX_CHECK(settings.is_object(), kBad, "params", "must be an object of planner settings");
  }
  io::paramsFromJson(settings, query.params, "params");
  for (const char* key : kTopLevelSettings) {
    if (!r.given(key)) continue;
    TAUEX_CHECK(!settings.contains(key), kBad, key,
                std::string("given twice (here and as params.") + key + ")");
    setTopLevel(query.params, key, r.number(key));
  }
  r.finish();
  const long long iterations = query.params.getInt("iterations");
  TAUEX_CHECK(iterations <= max_iterations, ErrorCode::kInvalidParameter, "iterations",
              "at most " + std::to_string(max_iterations) +
                  " on this server (tauex serve --max-plan-iterations)");
  return query;
}

}  // namespace tauex::server
