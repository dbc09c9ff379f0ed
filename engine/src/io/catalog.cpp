#include "tauex/io/catalog.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "tauex/core/error.hpp"
#include "tauex/geometry/collision.hpp"
#include "tauex/io/install_paths.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/json_util.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/io/scene_io.hpp"

#ifndef TAUEX_SCENES_DIR
#define TAUEX_SCENES_DIR "scenes"
#endif

namespace tauex::io {

namespace fs = std::filesystem;

namespace {
std::vector<fs::path> jsonFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

template <typename Map>
std::string knownIds(const Map& m) {
  std::string s;
  for (const auto& [id, unused] : m) s += (s.empty() ? "" : ", ") + id;
  return s.empty() ? "none" : s;
}

/// Why a JSON file in a scenes directory is not a scene ("" if it looks like one): a scene is
/// an object with a `workspace`; anything else (a scenario, a study definition) is skipped.
std::string notAScene(const nlohmann::json& j) {
  if (!j.is_object()) return "not a JSON object";
  if (!j.contains("workspace")) return "no 'workspace' key";
  return "";
}

/// The same for a robot file: an object with `joints`, or with `urdf` (a URDF wrapper).
std::string notARobot(const nlohmann::json& j) {
  if (!j.is_object()) return "not a JSON object";
  if (!j.contains("joints") && !j.contains("urdf")) return "no 'joints' or 'urdf' key";
  return "";
}
}  // namespace

std::string Catalog::defaultDir() {
  const char* env = std::getenv("TAUEX_SCENES_DIR");
  if (env != nullptr && *env != '\0') return env;
  const std::string share = installedShareDir();
  return share.empty() ? std::string(TAUEX_SCENES_DIR) : share + "/scenes";
}

Catalog Catalog::load(const std::string& dir) {
  TAUEX_CHECK(fs::is_directory(dir), ErrorCode::kIoError, dir, "scenes directory not found");
  Catalog c;
  // Records `file` as skipped when `why` (why it is not a `what`) is not empty; returns that.
  const auto skipped = [&](const std::string& file, const char* what, const std::string& why) {
    if (!why.empty()) c.skipped_.push_back(file + ": not a " + what + " (" + why + "), skipped");
    return !why.empty();
  };
  for (const auto& f : jsonFiles(fs::path(dir) / "robots")) {
    if (skipped(f.string(), "robot", notARobot(readJsonFile(f.string())))) continue;
    c.addRobot(loadRobot(f.string()));
  }
  for (const auto& f : jsonFiles(dir)) {
    const std::string file = f.string();
    if (skipped(file, "scene", notAScene(readJsonFile(file)))) continue;
    geometry::Scene s = loadScene(file);
    withFileContext(file, [&] {
      c.addScene(std::move(s), file, true);
      return 0;
    });
  }
  return c;
}

std::shared_ptr<const robot::RobotModel> Catalog::robot(const std::string& id) const {
  const auto it = robots_.find(id);
  TAUEX_CHECK(it != robots_.end(), ErrorCode::kUnknownRobot, "robot",
              "no robot '" + id + "' (known: " + knownIds(robots_) + ")");
  return it->second;
}

const SceneEntry& Catalog::scene(const std::string& id) const {
  const auto it = scenes_.find(id);
  TAUEX_CHECK(it != scenes_.end(), ErrorCode::kUnknownScene, "scene",
              "no scene '" + id + "' (known: " + knownIds(scenes_) + ")");
  return it->second;
}

std::vector<std::shared_ptr<const robot::RobotModel>> Catalog::robots() const {
  std::vector<std::shared_ptr<const robot::RobotModel>> out;
  for (const auto& [id, r] : robots_) out.push_back(r);
  return out;
}

std::vector<SceneEntry> Catalog::scenes() const {
  std::vector<SceneEntry> out;
  for (const auto& [id, s] : scenes_) out.push_back(s);
  return out;
}

void Catalog::addRobot(robot::RobotModel model) {
  const std::string id = model.id();
  robots_[id] = std::make_shared<const robot::RobotModel>(std::move(model));
}

void Catalog::checkScene(geometry::Scene& scene) const {
  const auto it = robots_.find(scene.robot);
  TAUEX_CHECK(it != robots_.end(), ErrorCode::kInvalidScene, "robot",
              "no robot '" + scene.robot + "' (known: " + knownIds(robots_) + ")");
  checkSceneForRobot(scene, *it->second);
}

void Catalog::addScene(geometry::Scene scene, std::string file, bool builtin) {
  checkScene(scene);
  const std::string id = scene.id;
  scenes_[id] = SceneEntry{std::make_shared<const geometry::Scene>(std::move(scene)),
                           std::move(file), builtin};
}

void checkSceneForRobot(geometry::Scene& scene, const robot::RobotModel& model) {
  if (scene.start.empty())
    scene.start.assign(model.home().data(), model.home().data() + model.dof());
  const VecX q = scene.startOr(model.home());
  model.checkConfiguration(q, "start", ErrorCode::kInvalidScene);
  // The caller owns the model; the collision checker only borrows it for this call.
  const std::shared_ptr<const robot::RobotModel> borrowed(std::shared_ptr<void>(), &model);
  const geometry::CollisionReport report =
      geometry::SceneCollision(borrowed, std::make_shared<const geometry::Scene>(scene)).check(q);
  if (report.collision()) {
    const auto& joints = model.joints();
    const std::string link =
        report.link >= 0 ? joints[static_cast<std::size_t>(report.link)].link_name : "a link";
    std::string what;
    switch (report.kind) {
      case geometry::ContactKind::kWorkspace: what = "leaves the workspace"; break;
      case geometry::ContactKind::kSelf:
        what = "touches link " + joints[static_cast<std::size_t>(report.other)].link_name;
        break;
      case geometry::ContactKind::kObstacle:
        what = "touches obstacles[" + std::to_string(report.other) + "]";
        break;
      case geometry::ContactKind::kNone: break;
    }
    throw Error(ErrorCode::kInvalidScene, "start",
                "the robot is in collision at its start configuration: " + link + " " + what);
  }
  if (scene.safe_region.radius <= 0) {
    scene.safe_region.center = scene.X_WB.translation();
    scene.safe_region.radius = model.safeRegionRadius();
  }
}

}  // namespace tauex::io
