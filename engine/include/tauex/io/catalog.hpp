#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tauex/geometry/scene.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::io {

/// A scene together with the robot it was checked against.
struct SceneEntry {
  std::shared_ptr<const geometry::Scene> scene;
  std::string file;      ///< where it was loaded from ("" for scenes added at run time)
  bool builtin = false;  ///< shipped in the scenes directory
};

/// The robots and scenes a process knows: the built-in ones from a scenes directory
/// (robots in DIR/robots/*.json, scenes in DIR/*.json) plus any added at run time. Every scene
/// is checked against its robot when it enters. Thread-compatible: load, then share const.
class Catalog {
 public:
  /// Loads every robot and scene below `dir`. A JSON file that is not a scene (an object
  /// without `workspace`, e.g. a scenario next to the scenes) or not a robot (without
  /// `joints`) is skipped and named in skipped(); a file that is one is validated strictly.
  /// \throws tauex::Error for the first file that fails validation, naming file and field.
  static Catalog load(const std::string& dir);

  /// The scenes directory shipped with tauex: $TAUEX_SCENES_DIR if set, else an installed
  /// tree's `<prefix>/share/tauex/scenes`, else the source tree's `scenes/` (compiled in).
  static std::string defaultDir();

  /// One message per file load() skipped ("<file>: not a scene (no 'workspace' key), skipped").
  const std::vector<std::string>& skipped() const { return skipped_; }

  /// \throws tauex::Error unknown_robot listing the known ids.
  std::shared_ptr<const robot::RobotModel> robot(const std::string& id) const;
  /// \throws tauex::Error unknown_scene listing the known ids.
  const SceneEntry& scene(const std::string& id) const;

  std::vector<std::shared_ptr<const robot::RobotModel>> robots() const;
  std::vector<SceneEntry> scenes() const;
  bool hasScene(const std::string& id) const { return scenes_.count(id) > 0; }
  bool hasRobot(const std::string& id) const { return robots_.count(id) > 0; }

  void addRobot(robot::RobotModel model);
  /// Checks the scene against its robot of this catalog (checkSceneForRobot).
  /// \throws tauex::Error (invalid_scene) naming the field, or the robot if it is not here.
  void checkScene(geometry::Scene& scene) const;
  /// Checks the scene (checkScene) and adds it.
  void addScene(geometry::Scene scene, std::string file = "", bool builtin = false);

 private:
  std::map<std::string, std::shared_ptr<const robot::RobotModel>> robots_;
  std::map<std::string, SceneEntry> scenes_;
  std::vector<std::string> skipped_;
};

/// Checks that a scene suits a robot and fills defaults that depend on it: the start
/// configuration has dof() values within the joint limits (an empty start means the robot's
/// home), and a missing safe region becomes the ball of the robot's safe-region radius around
/// the base.
/// \throws tauex::Error (invalid_scene) naming the field.
void checkSceneForRobot(geometry::Scene& scene, const robot::RobotModel& model);

}  // namespace tauex::io
