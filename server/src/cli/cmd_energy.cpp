#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/args.hpp"
#include "cli/output.hpp"

#include "tauex/core/error.hpp"
#include "tauex/cost/energy.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/json_util.hpp"
#include "tauex/io/path_io.hpp"

namespace tauex::cli {
namespace {

constexpr const char* kUsage =
    R"(usage: tauex energy --robot ID --path FILE (--speed V | --duration T) [--json]
                    [--control-rate HZ] [--scenes-dir DIR]

Costs of one path: its joint-space length (ED), its ISTA cost, and its true energy, the
integral of τᵀτ over a simulated execution (cubic-spline timing law, computed-torque + PID
controller, Simbody forward dynamics), with the tracking error, the peak torque per joint and
whether the motion stays within the robot's torque limits.

  --robot ID          robot id (e.g. arm6)
  --path FILE         the path: JSON [[q...], ...] or {"path": [[...]]}, or CSV with one
                      configuration per line (joint angles in rad, optional header)
  --speed V           average joint speed of the execution [rad/s] (default 0.8)
  --duration T        duration of the execution [s] (instead of --speed)
  --control-rate HZ   controller sample rate (default 1000)
  --json              print JSON: ed, ista, energy, duration_s, max_tracking_error_rad,
                      max_torque_nm, admissible
  --scenes-dir DIR    where robots/ and scenes live (default: the built-in scenes directory)
)";

int run(const std::vector<std::string>& argv) {
  const Args args(argv, usageValueOptions(kUsage), {"json"});
  if (args.help(kUsage)) return 0;
  const std::string robot_id = args.required("robot");
  const std::string path_file = args.required("path");
  TAUEX_CHECK(!(args.option("speed") && args.option("duration")), ErrorCode::kInvalidArgument,
              "--duration", "give either --speed or --duration, not both");
  const io::Catalog catalog = loadCatalog(args.option("scenes-dir", io::Catalog::defaultDir()));
  const auto robot = catalog.robot(robot_id);
  const std::vector<VecX> path = io::loadPath(path_file);
  TAUEX_CHECK(!path.empty(), ErrorCode::kInvalidPath, path_file, "the path is empty");

  cost::ExecutionOptions options;
  options.speed = args.number("speed").value_or(0.8);
  options.duration = args.number("duration").value_or(0.0);
  TAUEX_CHECK(!args.option("duration") || options.duration > 0.0, ErrorCode::kInvalidArgument,
              "--duration", "must be positive [s]");
  options.control_rate = args.number("control-rate").value_or(1000.0);
  options.record_every = 0;
  const cost::ExecutionResult r = cost::executePath(*robot, path, options);
  const double ed = cost::pathCost(*cost::makeCost("ed", robot), path);
  const double ista = cost::pathCost(*cost::makeCost("ista", robot), path);

  if (args.flag("json")) {
    const nlohmann::json out = {{"ed", ed},
                                {"ista", ista},
                                {"energy", r.energy},
                                {"duration_s", r.duration},
                                {"max_tracking_error_rad", r.max_tracking_error},
                                {"max_torque_nm", io::toJson(r.max_torque)},
                                {"admissible", r.admissible}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << "robot " << robot->id() << ", path of " << path.size() << " configurations\n\n";
  Table summary({"quantity", "value", "unit"});
  summary.addRow({"ED length", fixed(ed, 4), "rad"});
  summary.addRow({"ISTA cost", fixed(ista, 4), "N²·m²·s"});
  summary.addRow({"true energy", fixed(r.energy, 4), "N²·m²·s"});
  summary.addRow({"duration T", fixed(r.duration, 3), "s"});
  summary.addRow({"max tracking error", fixed(r.max_tracking_error * 1e3, 4), "mrad"});
  summary.addRow({"admissible", r.admissible ? "yes" : "no (torque limit exceeded)", ""});
  summary.print(std::cout);
  std::cout << "\n";
  Table torques({"joint", "max |τ| [N·m]", "limit [N·m]", "within"});
  for (int k = 0; k < robot->dof(); ++k) {
    const auto& joint = robot->joints()[static_cast<std::size_t>(robot->planningJoint(k))];
    const bool ok = r.max_torque[k] <= robot->torqueLimits()[k];
    torques.addRow({joint.name, fixed(r.max_torque[k], 3), fixed(robot->torqueLimits()[k], 1),
                    ok ? "yes" : "NO"});
  }
  torques.print(std::cout);
  return 0;
}

}  // namespace

Command energyCommand() {
  return {"energy", "ED, ISTA and simulated true energy of a path", &run};
}

}  // namespace tauex::cli
