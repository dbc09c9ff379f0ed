#include <filesystem>
#include <iostream>
#include <optional>

#include "cli/args.hpp"
#include "cli/output.hpp"

#include "tauex/core/error.hpp"
#include "tauex/experiments/explorable_volume.hpp"
#include "tauex/geometry/volume.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/json_util.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/io/scene_io.hpp"
#include "tauex/io/scene_placement.hpp"
#include "tauex/io/urdf_robot_io.hpp"

namespace tauex::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage = R"(usage: tauex scenes list [--json] [--scenes-dir DIR]
       tauex scenes show ID [--json] [--scenes-dir DIR]
       tauex scenes validate [FILE|DIR ...] [--json] [--scenes-dir DIR]
       tauex scenes explorable ID [--robot ID] [--samples N] [--resolution M] [--json]

List the scenes with their workspace and free volume, show one, or validate scene and robot
files. `validate` checks every JSON file given (directories recursively; default: the scenes
directory): robots (files with "joints", or "urdf" for a wrapped URDF) and scenes, each scene against its robot. Each error
names the file and the JSON path of the bad field; the exit status is 1 if any file fails.
`explorable` prints what the robot's sensor can explore in the scene at all: the volume a map
of the scene gets from scans at the start and at sampled collision-free configurations (no
motion, no energy), the reference of an exploration study's thresholds.

  --json            print JSON instead of text
  --robot ID        explorable: the robot whose sensor scans (default: the scene's own; another
                    is placed at the scene's base as a run places it)
  --samples N       explorable: configurations scanned (default 2000, as a study)
  --resolution M    explorable: map cell size in m (default 0.04, as a run)
  --scenes-dir DIR  where robots/ and scenes live (default: the built-in scenes directory,
                    or $TAUEX_SCENES_DIR)
)";

int list(const io::Catalog& catalog, bool json) {
  nlohmann::json out = nlohmann::json::array();
  Table t({"id", "robot", "obstacles", "workspace [m³]", "free [m³]", "occupied [m³]", "name"});
  for (const auto& e : catalog.scenes()) {
    const auto& s = *e.scene;
    const geometry::SceneVolumes v = geometry::sceneVolumes(s);
    out.push_back({{"id", s.id},
                   {"name", s.name},
                   {"robot", s.robot},
                   {"obstacles", s.obstacles.size()},
                   {"volumes", io::toJson(v)},
                   {"description", s.description}});
    t.addRow({s.id, s.robot, std::to_string(s.obstacles.size()), fixed(v.workspace, 3),
              fixed(v.free, 3), fixed(v.occupied, 3), s.name});
  }
  if (json) {
    std::cout << out.dump(2) << "\n";
  } else {
    t.print(std::cout);
  }
  return 0;
}

int show(const io::Catalog& catalog, const std::string& id, bool json) {
  const auto& s = *catalog.scene(id).scene;
  if (json) {
    std::cout << io::sceneToJson(s, false).dump(2) << "\n";
    return 0;
  }
  const geometry::SceneVolumes v = geometry::sceneVolumes(s);
  std::cout << s.id << " — " << s.name << "\n" << s.description << "\n\n";
  std::cout << "robot " << s.robot << ", workspace " << fixed(v.workspace, 3) << " m³, free "
            << fixed(v.free, 3) << " m³ (grid " << v.resolution
            << " m), safe region r = " << fixed(s.safe_region.radius, 2) << " m\n\n";
  Table t({"#", "type", "name", "at [m]", "size"});
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const auto& o = s.obstacles[i];
    const Vec3 p = o.X_WO.translation();
    std::string size;
    switch (o.type) {
      case geometry::ShapeType::kBox:
        size = fixed(o.size.x(), 2) + " x " + fixed(o.size.y(), 2) + " x " + fixed(o.size.z(), 2);
        break;
      case geometry::ShapeType::kSphere: size = "r " + fixed(o.radius, 2); break;
      case geometry::ShapeType::kCylinder:
      case geometry::ShapeType::kCapsule:
        size = "r " + fixed(o.radius, 2) + ", l " + fixed(o.length, 2);
        break;
      case geometry::ShapeType::kMesh:
        size = o.mesh_file + " (" + std::to_string(o.mesh.triangles.size()) + " triangles)";
        break;
    }
    t.addRow({std::to_string(i), geometry::shapeTypeName(o.type), o.name,
              fixed(p.x(), 2) + ", " + fixed(p.y(), 2) + ", " + fixed(p.z(), 2), size});
  }
  t.print(std::cout);
  return 0;
}

void collect(const fs::path& p, std::vector<fs::path>& files) {
  if (fs::is_directory(p)) {
    for (const auto& e : fs::recursive_directory_iterator(p)) {
      if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
    }
  } else {
    files.push_back(p);
  }
}

int validate(const std::vector<std::string>& targets, const std::string& scenes_dir, bool json) {
  std::vector<fs::path> files;
  for (const auto& t : targets) collect(t, files);
  if (targets.empty()) collect(scenes_dir, files);
  std::sort(files.begin(), files.end());
  TAUEX_CHECK(!files.empty(), ErrorCode::kInvalidArgument, "validate", "no JSON files found");

  // Robots first, so scenes can be checked against robots given alongside them.
  io::Catalog catalog = loadCatalog(scenes_dir);
  struct Outcome {
    std::string file, kind;
    std::optional<Error> error;
  };
  std::vector<Outcome> outcomes;
  std::vector<std::pair<fs::path, nlohmann::json>> scenes;
  for (const auto& f : files) {
    Outcome o{f.string(), "robot", std::nullopt};
    try {
      const nlohmann::json j = io::readJsonFile(f.string());
      if (!j.is_object() || (!j.contains("joints") && !io::isUrdfWrapper(j))) {
        scenes.emplace_back(f, j);
        continue;
      }
      catalog.addRobot(io::withFileContext(f.string(), [&] {
        return io::isUrdfWrapper(j) ? io::robotFromUrdfFile(j, f.string()) : io::robotFromJson(j);
      }));
    } catch (const Error& e) {
      o.error = e;
    }
    outcomes.push_back(o);
  }
  for (const auto& [f, j] : scenes) {
    Outcome o{f.string(), "scene", std::nullopt};
    try {
      io::withFileContext(f.string(), [&] {
        const std::string dir = f.parent_path().empty() ? "." : f.parent_path().string();
        catalog.addScene(io::sceneFromJson(j, dir), f.string());
        return 0;
      });
    } catch (const Error& e) {
      o.error = e;
    }
    outcomes.push_back(o);
  }
  int failures = 0;
  nlohmann::json out = nlohmann::json::array();
  for (const auto& o : outcomes) {
    const std::optional<Error>& e = o.error;
    failures += e ? 1 : 0;
    if (json) {
      nlohmann::json r = {{"file", o.file}, {"kind", o.kind}, {"valid", !e}};
      if (e)
        r["error"] = {{"code", e->codeName()}, {"where", e->where()}, {"message", e->detail()}};
      out.push_back(r);
    } else if (!e) {
      std::cout << "ok    " << o.kind << "  " << o.file << "\n";
    } else {
      std::cerr << "FAIL  " << e->where() << ": " << e->detail() << " [" << e->codeName() << "]\n";
    }
  }
  if (json) std::cout << out.dump(2) << "\n";
  if (!json) {
    std::cout << outcomes.size() - static_cast<std::size_t>(failures) << " valid, " << failures
              << " invalid\n";
  }
  return failures == 0 ? 0 : 1;
}

int explorable(const io::Catalog& catalog, const std::string& id, const Args& args) {
  const auto own = catalog.scene(id).scene;
  const auto robot = catalog.robot(args.option("robot", own->robot));
  const auto scene = io::placeRobot(own, *robot, ErrorCode::kInvalidArgument, "--robot",
                                    io::kPlacementMargin, catalog.robot(own->robot).get());
  const long long samples = experiments::explorableSamples(
      args.number("samples").value_or(experiments::kDefaultExplorableSamples), "--samples");
  const double resolution = args.number("resolution").value_or(0.04);
  const experiments::ExplorableVolume v =
      experiments::explorableVolume(scene, robot, resolution, samples);
  if (args.flag("json")) {
    std::cout << nlohmann::json{{"scene", id},
                                {"robot", robot->id()},
                                {"resolution", resolution},
                                {"samples", samples},
                                {"scans", v.scans},
                                {"draws", v.draws},
                                {"explored_m3", v.explored_m3}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << id << " with " << robot->id() << ": explorable volume " << fixed(v.explored_m3, 3)
              << " m³ (" << v.scans << " scans of " << v.draws << " configurations drawn, cells of "
              << fixed(resolution, 3) << " m)\n";
  }
  return 0;
}

int run(const std::vector<std::string>& argv) {
  const Args args(argv, usageValueOptions(kUsage), {"json"});
  if (args.help(kUsage)) return 0;
  const auto& pos = args.positionals();
  TAUEX_CHECK(!pos.empty(), ErrorCode::kInvalidArgument, "scenes",
              "expected 'list', 'show ID' or 'validate [FILE|DIR ...]' (see tauex scenes --help)");
  const std::string dir = args.option("scenes-dir", io::Catalog::defaultDir());
  if (pos[0] == "validate") {
    return validate(std::vector<std::string>(pos.begin() + 1, pos.end()), dir, args.flag("json"));
  }
  const io::Catalog catalog = loadCatalog(dir);
  if (pos[0] == "list") return list(catalog, args.flag("json"));
  if (pos[0] == "show") {
    TAUEX_CHECK(pos.size() == 2, ErrorCode::kInvalidArgument, "scenes show",
                "expected one scene id");
    return show(catalog, pos[1], args.flag("json"));
  }
  if (pos[0] == "explorable") {
    TAUEX_CHECK(pos.size() == 2, ErrorCode::kInvalidArgument, "scenes explorable",
                "expected one scene id");
    return explorable(catalog, pos[1], args);
  }
  throw Error(ErrorCode::kInvalidArgument, "scenes",
              "unknown action '" + pos[0] + "' (list, show, validate, explorable)");
}

}  // namespace

Command scenesCommand() {
  return {"scenes", "list, show or validate scenes and robot files", &run};
}

}  // namespace tauex::cli
