#include <iostream>

#include "cli/args.hpp"
#include "cli/output.hpp"

#include "tauex/core/error.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/json_util.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/robot/holding_torque.hpp"

namespace tauex::cli {
namespace {

constexpr const char* kUsage = R"(usage: tauex robots list [--json] [--scenes-dir DIR]
       tauex robots show ID [--json] [--scenes-dir DIR]
       tauex robots validate FILE ... [--json]
       tauex robots holding ID [--json] [--scenes-dir DIR]

List the robots tauex knows, or show one: joints with limits, links with mass, the tool
frame and the wrist sensor. `validate` checks robot files of either format (tauex's joint list,
or a wrapper that names a URDF); each error names the file and the field or URDF element, and
the exit status is 1 if any file fails. `holding` prints the largest static torque each joint
needs to hold the robot still anywhere in its joint ranges (its own masses, gravity along -z of
the base), twice that (the rule that fixes arm6's torque limits) beside the file's limit, and
the robot's energy unit: the energy of holding it for one second in its heaviest pose, the
default unit of an exploration study.

  --json            print JSON instead of a table
  --scenes-dir DIR  where robots/ and scenes live (default: the built-in scenes directory,
                    or $TAUEX_SCENES_DIR)
)";

void printRobot(const robot::RobotModel& m) {
  std::cout << m.id() << " — " << m.name() << "\n";
  if (!m.description().empty()) std::cout << m.description() << "\n";
  std::cout << "\n"
            << m.numJoints() << " joints, " << m.dof() << " planning degrees of freedom\n\n";
  Table t({"joint", "link", "parent", "axis", "limits [rad]", "v_max [rad/s]", "tau_max [N·m]",
           "mass [kg]", "fixed"});
  for (const auto& j : m.joints()) {
    const std::string parent =
        j.parent < 0 ? "base" : m.joints()[static_cast<std::size_t>(j.parent)].link_name;
    t.addRow({j.name, j.link_name, parent,
              fixed(j.axis.x(), 0) + "," + fixed(j.axis.y(), 0) + "," + fixed(j.axis.z(), 0),
              "[" + fixed(j.position_min, 2) + ", " + fixed(j.position_max, 2) + "]",
              fixed(j.velocity_max, 1), fixed(j.torque_max, 1), fixed(j.inertia.mass, 2),
              j.fixed ? "yes" : ""});
  }
  t.print(std::cout);
  const auto& s = m.sensor();
  std::cout << "\nsensor: " << s.rows << "x" << s.cols << " depth readings, fov "
            << fixed(s.fov_horizontal, 2) << " x " << fixed(s.fov_vertical, 2) << " rad, range "
            << fixed(s.min_range, 2) << "–" << fixed(s.max_range, 2) << " m, on link "
            << m.joints()[static_cast<std::size_t>(s.mount.joint)].link_name << "\n";
  std::cout << "home: [";
  for (int i = 0; i < m.dof(); ++i) std::cout << (i ? ", " : "") << fixed(m.home()[i], 3);
  std::cout << "] rad\n";
}

int validate(const std::vector<std::string>& files, bool json) {
  TAUEX_CHECK(!files.empty(), ErrorCode::kInvalidArgument, "robots validate",
              "expected one or more robot files");
  int failures = 0;
  nlohmann::json out = nlohmann::json::array();
  for (const auto& f : files) {
    nlohmann::json r = {{"file", f}, {"valid", true}};
    try {
      const robot::RobotModel m = io::loadRobot(f);
      r["id"] = m.id();
      r["dof"] = m.dof();
      if (!json) std::cout << "ok    " << f << " (" << m.id() << ", " << m.dof() << " DOF)\n";
    } catch (const Error& e) {
      ++failures;
      r["valid"] = false;
      r["error"] = {{"code", e.codeName()}, {"where", e.where()}, {"message", e.detail()}};
      if (!json)
        std::cerr << "FAIL  " << e.where() << ": " << e.detail() << " [" << e.codeName() << "]\n";
    }
    out.push_back(r);
  }
  if (json) std::cout << out.dump(2) << "\n";
  return failures == 0 ? 0 : 1;
}

int run(const std::vector<std::string>& argv) {
  const Args args(argv, {"scenes-dir"}, {"json"});
  if (args.help(kUsage)) return 0;
  const auto& pos = args.positionals();
  TAUEX_CHECK(!pos.empty(), ErrorCode::kInvalidArgument, "robots",
              "expected 'list', 'show ID', 'validate FILE ...' or 'holding ID' (see tauex robots "
              "--help)");
  if (pos[0] == "validate") {
    return validate(std::vector<std::string>(pos.begin() + 1, pos.end()), args.flag("json"));
  }
  const io::Catalog catalog = loadCatalog(args.option("scenes-dir", io::Catalog::defaultDir()));
  if (pos[0] == "list") {
    nlohmann::json out = nlohmann::json::array();
    Table t({"id", "dof", "joints", "name"});
    for (const auto& r : catalog.robots()) {
      out.push_back({{"id", r->id()},
                     {"name", r->name()},
                     {"dof", r->dof()},
                     {"joints", r->numJoints()},
                     {"description", r->description()}});
      t.addRow({r->id(), std::to_string(r->dof()), std::to_string(r->numJoints()), r->name()});
    }
    if (args.flag("json")) {
      std::cout << out.dump(2) << "\n";
    } else {
      t.print(std::cout);
    }
    return 0;
  }
  if (pos[0] == "holding") {
    TAUEX_CHECK(pos.size() == 2, ErrorCode::kInvalidArgument, "robots holding",
                "expected one robot id");
    const auto robot = catalog.robot(pos[1]);
    const robot::HoldingTorques h = robot::worstHoldingTorques(*robot);
    nlohmann::json joints = nlohmann::json::array();
    Table t({"joint", "holding [N·m]", "2 x holding [N·m]", "limit in file [N·m]"});
    for (int j = 0; j < robot->dof(); ++j) {
      const auto& name = robot->joints()[static_cast<std::size_t>(robot->planningJoint(j))].name;
      const double limit = robot->torqueLimits()(j);
      joints.push_back(
          {{"name", name}, {"holding_torque", h.per_joint(j)}, {"torque_limit", limit}});
      t.addRow({name, fixed(h.per_joint(j), 3), fixed(2 * h.per_joint(j), 3), fixed(limit, 3)});
    }
    if (args.flag("json")) {
      std::cout << nlohmann::json{{"robot", robot->id()},
                                  {"joints", joints},
                                  {"max_holding_norm_sq", h.max_norm_sq},
                                  {"heaviest_pose", io::toJson(h.heaviest_pose)},
                                  {"energy_unit", robot::holdingEnergyUnit(*robot)}}
                       .dump(2)
                << "\n";
      return 0;
    }
    t.print(std::cout);
    std::cout << "\nenergy unit (holding the heaviest pose for 1 s): "
              << fixed(robot::holdingEnergyUnit(*robot), 1) << " N²·m²·s\n";
    return 0;
  }
  if (pos[0] == "show") {
    TAUEX_CHECK(pos.size() == 2, ErrorCode::kInvalidArgument, "robots show",
                "expected one robot id");
    const auto robot = catalog.robot(pos[1]);
    if (args.flag("json")) {
      std::cout << io::robotToJson(*robot).dump(2) << "\n";
    } else {
      printRobot(*robot);
    }
    return 0;
  }
  throw Error(ErrorCode::kInvalidArgument, "robots",
              "unknown action '" + pos[0] + "' (list, show, validate, holding)");
}

}  // namespace

Command robotsCommand() {
  return {"robots", "list the robots, or show one", &run};
}

}  // namespace tauex::cli
