#include <iostream>

#include "cli/args.hpp"
#include "cli/output.hpp"

#include "plan/motion_plan.hpp"
#include "tauex/core/error.hpp"
#include "tauex/io/catalog.hpp"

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

int run(const std::vector<std::string>& argv) {
  const Args args(argv,
                  {"scene", "robot", "start", "goal", "planner", "cost", "iterations", "seed",
                   "step", "goal-radius", "time-limit", "speed", "scenes-dir"},
                  {"json"});
  if (args.help(kUsage)) return 0;
  TAUEX_CHECK(args.positionals().empty(), ErrorCode::kInvalidArgument, "plan",
              "unexpected argument '" + (args.positionals().empty() ? "" : args.positionals()[0]) +
                  "' (see tauex plan --help)");
  const io::Catalog catalog = loadCatalog(args.option("scenes-dir", io::Catalog::defaultDir()));
  const io::SceneEntry& entry = catalog.scene(args.option("scene", "four_spheres"));
  const auto model = catalog.robot(args.option("robot", entry.scene->robot));
  geometry::Scene scene = *entry.scene;
  io::checkSceneForRobot(scene, *model);
  auto scene_ptr = std::make_shared<const geometry::Scene>(std::move(scene));

  const std::string planner_name = args.option("planner", "rrt_star");
  const std::string cost_name = args.option("cost", "ista");
  server::MotionPlanQuery query =
      server::makeMotionPlanQuery(model, scene_ptr, planner_name, cost_name);
  ParamSet& params = query.params;
  if (auto v = args.number("iterations")) params.setNumber("iterations", *v, "--iterations");
  if (auto v = args.number("step")) params.setNumber("step", *v, "--step");
  if (auto v = args.number("goal-radius")) params.setNumber("goal_radius", *v, "--goal-radius");
  if (auto v = args.number("time-limit")) params.setNumber("time_limit", *v, "--time-limit");
  const double speed = args.number("speed").value_or(0.8);
  TAUEX_CHECK(speed > 0, ErrorCode::kInvalidArgument, "--speed", "must be positive [rad/s]");
  query.speed = speed;
  query.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, kMaxSeed));
  if (auto text = args.option("start"))
    query.start = parseConfiguration(*text, model->dof(), "--start");
  if (auto text = args.option("goal"))
    query.goal = parseConfiguration(*text, model->dof(), "--goal");

  const nlohmann::json out = server::motionPlanJson(query, server::planMotion(query));
  const bool found = out["found"].get<bool>();
  if (args.flag("json")) {
    std::cout << out.dump(2) << "\n";
    return found ? 0 : 2;
  }
  std::cout << planner_name << " with " << cost_name << " in " << scene_ptr->id << " ("
            << model->id() << "), seed " << query.seed << ": " << out["status"].get<std::string>()
            << " after " << out["iterations"] << " iterations, " << out["tree_size"] << " nodes, "
            << fixed(out["planning_time_s"].get<double>(), 3) << " s\n";
  if (found) {
    Table t({"path vertices", "ista [N²·m²·s]", "ed [rad]", "energy [N²·m²·s]", "speed [rad/s]",
             "admissible"});
    t.addRow({std::to_string(out["path"].size()), fixed(out["ista"].get<double>(), 4),
              fixed(out["ed"].get<double>(), 4), fixed(out["energy"].get<double>(), 4),
              fixed(speed, 2), out["admissible"].get<bool>() ? "yes" : "no"});
    t.print(std::cout);
  }
  return found ? 0 : 2;
}

}  // namespace

Command planCommand() {
  return {"plan", "plan one low-energy motion (RRT, RRT*, PRM with ED or ISTA)", &run};
}

}  // namespace tauex::cli
