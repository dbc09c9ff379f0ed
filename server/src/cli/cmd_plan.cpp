#include <cmath>
#include <iostream>
#include <sstream>

#include "cli/args.hpp"
#include "cli/output.hpp"

#include "tauex/core/error.hpp"
#include "tauex/core/random.hpp"
#include "tauex/cost/energy.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/json_util.hpp"
#include "tauex/planning/planner.hpp"
#include "tauex/planning/scene_validity_checker.hpp"

namespace tauex::cli {
namespace {

constexpr const char* kUsage =
    R"(usage: tauex plan --scene ID [--robot ID] [--start q1,...,qn --goal q1,...,qn]
                  [--planner rrt_star] [--cost ista] [--iterations 3000] [--seed 1]
                  [--step 1.0] [--goal-radius 0.2] [--time-limit S] [--speed 0.8] [--json]
                  [--scenes-dir DIR]

Plans one motion in a scene with RRT, RRT* or PRM minimising ED or ISTA, then scores the path
with both costs and executes it in simulation at the given average joint speed for its true
energy. Without --start/--goal a random valid pair is drawn from the seed. With ISTA as cost,
rrt_star is τ-RRT*; with ED, d-RRT*.

  --scene ID         scene (default four_spheres)
  --robot ID         robot (default: the scene's robot)
  --start, --goal    configurations [rad], comma-separated, one value per planning joint
  --planner NAME     rrt, rrt_star (default), prm
  --cost NAME        ed, ista (default)
  --iterations N     iteration limit (default 3000)
  --seed N           random seed (default 1)
  --step RAD         extension step (default 1.0; it also caps the RRT* radius)
  --goal-radius RAD  radius of the goal region around the goal (default 0.2)
  --time-limit S     wall-clock limit of planning (default none)
  --speed RAD/S      average joint speed of the executed motion (default 0.8)
  --json             print JSON: found, path, ista, ed, energy, planning_time_s, tree_size, ...
  --scenes-dir DIR   where robots/ and scenes live (default: the built-in scenes directory)
)";

VecX parseConfiguration(const std::string& text, int dof, const std::string& where) {
  const std::vector<double> values = parseNumberList(text, where);
  TAUEX_CHECK(static_cast<int>(values.size()) == dof, ErrorCode::kInvalidArgument, where,
              "expected " + std::to_string(dof) + " comma-separated values, got " +
                  std::to_string(values.size()));
  return Eigen::Map<const VecX>(values.data(), dof);
}

VecX randomValid(const planning::ValidityChecker& checker, const robot::RobotModel& model,
                 Rng& rng) {
  for (int attempt = 0; attempt < 100000; ++attempt) {
    VecX q(model.dof());
    for (int i = 0; i < model.dof(); ++i) {
      q[i] = rng.uniform(model.lowerLimits()[i], model.upperLimits()[i]);
    }
    if (checker.isValid(q)) return q;
  }
  throw Error(ErrorCode::kInvalidScenario, "scene", "found no valid configuration to plan from");
}

int run(const std::vector<std::string>& argv) {
  const Args args(argv,
                  {"scene", "robot", "start", "goal", "planner", "cost", "iterations", "seed",
                   "step", "goal-radius", "time-limit", "speed", "scenes-dir"},
                  {"json", "help"});
  if (args.flag("help")) {
    std::cout << kUsage;
    return 0;
  }
  TAUEX_CHECK(args.positionals().empty(), ErrorCode::kInvalidArgument, "plan",
              "unexpected argument '" + (args.positionals().empty() ? "" : args.positionals()[0]) +
                  "' (see tauex plan --help)");
  const io::Catalog catalog =
      io::Catalog::load(args.option("scenes-dir", io::Catalog::defaultDir()));
  const io::SceneEntry& entry = catalog.scene(args.option("scene", "four_spheres"));
  const auto model = catalog.robot(args.option("robot", entry.scene->robot));
  geometry::Scene scene = *entry.scene;
  io::checkSceneForRobot(scene, *model);
  auto scene_ptr = std::make_shared<const geometry::Scene>(std::move(scene));
  auto checker = std::make_shared<planning::SceneValidityChecker>(model, scene_ptr);

  const std::string planner_name = args.option("planner", "rrt_star");
  const std::string cost_name = args.option("cost", "ista");
  ParamSet params(planning::plannerParamSpecs(planner_name));
  if (auto v = args.number("iterations")) params.setNumber("iterations", *v, "--iterations");
  if (auto v = args.number("step")) params.setNumber("step", *v, "--step");
  if (auto v = args.number("goal-radius")) params.setNumber("goal_radius", *v, "--goal-radius");
  if (auto v = args.number("time-limit")) params.setNumber("time_limit", *v, "--time-limit");
  const double speed = args.number("speed").value_or(0.8);
  TAUEX_CHECK(speed > 0, ErrorCode::kInvalidArgument, "--speed", "must be positive [rad/s]");
  const double seed_value = args.number("seed").value_or(1.0);
  TAUEX_CHECK(seed_value >= 0 && seed_value == std::floor(seed_value), ErrorCode::kInvalidArgument,
              "--seed", "must be a non-negative integer");
  const auto seed = static_cast<std::uint64_t>(seed_value);

  std::shared_ptr<const cost::EdgeCost> cost = cost::makeCost(cost_name, model);
  const std::shared_ptr<const cost::EdgeCost> ed = cost::makeCost("ed", model);
  const std::shared_ptr<const cost::EdgeCost> ista = cost::makeCost("ista", model);

  Rng pair_rng = Rng(seed).split(1);
  const bool given_start = args.option("start").has_value();
  const bool given_goal = args.option("goal").has_value();
  const VecX start = given_start
                         ? parseConfiguration(*args.option("start"), model->dof(), "--start")
                         : randomValid(*checker, *model, pair_rng);
  const VecX goal = given_goal ? parseConfiguration(*args.option("goal"), model->dof(), "--goal")
                               : randomValid(*checker, *model, pair_rng);
  if (given_start) model->checkConfiguration(start, "--start");
  if (given_goal) model->checkConfiguration(goal, "--goal");

  auto planner =
      planning::makePlanner(planner_name, checker, cost, model->lowerLimits(), model->upperLimits(),
                            planning::plannerSettings(planner_name, params));
  Rng rng(seed);
  const planning::PlanResult r = planner->solve(start, goal, rng);

  nlohmann::json out = {{"found", r.found()},
                        {"status", planning::planStatusName(r.status)},
                        {"planner", planner_name},
                        {"cost", cost_name},
                        {"robot", model->id()},
                        {"scene", scene_ptr->id},
                        {"seed", seed},
                        {"start", io::toJson(start)},
                        {"goal", io::toJson(goal)},
                        {"iterations", r.iterations},
                        {"planning_time_s", r.planning_time_s},
                        {"tree_size", r.tree_size},
                        {"speed", speed}};
  nlohmann::json path = nlohmann::json::array();
  for (const auto& q : r.path) path.push_back(io::toJson(q));
  out["path"] = path;
  out["ista"] = nullptr;
  out["ed"] = nullptr;
  out["energy"] = nullptr;
  if (r.found()) {
    out["planner_cost"] = r.cost;
    out["ista"] = cost::pathCost(*ista, r.path);
    out["ed"] = cost::pathCost(*ed, r.path);
    cost::ExecutionOptions options;
    options.speed = speed;
    options.record_every = 0;
    if (r.path.size() >= 2) {
      const cost::ExecutionResult e = cost::executePath(*model, r.path, options);
      out["energy"] = e.energy;
      out["admissible"] = e.admissible;
      out["duration_s"] = e.duration;
    } else {
      out["energy"] = 0.0;
      out["admissible"] = true;
      out["duration_s"] = 0.0;
    }
  }
  if (args.flag("json")) {
    std::cout << out.dump(2) << "\n";
    return r.found() ? 0 : 2;
  }
  std::cout << planner_name << " with " << cost_name << " in " << scene_ptr->id << " ("
            << model->id() << "), seed " << seed << ": " << planning::planStatusName(r.status)
            << " after " << r.iterations << " iterations, " << r.tree_size << " nodes, "
            << fixed(r.planning_time_s, 3) << " s\n";
  if (r.found()) {
    Table t({"path vertices", "ista [N²·m²·s]", "ed [rad]", "energy [N²·m²·s]", "speed [rad/s]",
             "admissible"});
    t.addRow({std::to_string(r.path.size()), fixed(out["ista"].get<double>(), 4),
              fixed(out["ed"].get<double>(), 4), fixed(out["energy"].get<double>(), 4),
              fixed(speed, 2), out["admissible"].get<bool>() ? "yes" : "no"});
    t.print(std::cout);
  }
  return r.found() ? 0 : 2;
}

}  // namespace

Command planCommand() {
  return {"plan", "plan one low-energy motion (RRT, RRT*, PRM with ED or ISTA)", kUsage, &run};
}

}  // namespace tauex::cli
