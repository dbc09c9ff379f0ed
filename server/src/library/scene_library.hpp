#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "pool/job_pool.hpp"
#include "storage/store.hpp"
#include "tauex/core/algorithm_info.hpp"
#include "tauex/core/run_request.hpp"
#include "tauex/geometry/volume.hpp"
#include "tauex/io/catalog.hpp"

namespace tauex::server {

/// The robots and scenes the server offers: the built-in catalog plus robots and scenes uploaded
/// through POST /robots and POST /scenes, which are stored and reloaded on start. Free volumes are
/// computed once per scene and cached: a built-in scene's when first asked for, an uploaded
/// scene's on a worker of the library right after upload (or load), never on a request thread.
/// Thread-safe.
class SceneLibrary {
 public:
  /// Loads the built-in catalog from `scenes_dir` and the uploaded robots and scenes from
  /// `store`.
  /// \throws tauex::Error when a built-in file fails validation.
  SceneLibrary(const std::string& scenes_dir, Store& store);

  std::shared_ptr<const robot::RobotModel> robot(const std::string& id) const;
  io::SceneEntry scene(const std::string& id) const;
  std::vector<std::shared_ptr<const robot::RobotModel>> robots() const;
  std::vector<io::SceneEntry> scenes() const;

  /// Reads and checks a run request against the library's robots and scenes, uploads
  /// included, with the parser `tauex run` uses (io::runRequestFromJson: same errors, field
  /// paths and defaults).
  /// \throws tauex::Error (invalid_scenario, unknown_robot, unknown_scene, unknown_algorithm,
  ///         invalid_parameter) naming the field.
  RunRequest runRequest(const nlohmann::json& body,
                        const std::vector<AlgorithmInfo>& algorithms) const;

  /// Free/occupied volumes of a scene on the default grid, cached; nullopt while an uploaded
  /// scene's are being computed.
  std::optional<geometry::SceneVolumes> volumes(const std::string& id);

  /// Grid cells (at 0.04 m) an uploaded scene's workspace may have: its volume grid and the
  /// run's map are bounded by it. 1.25e7 cells: e.g. a 9 m cube.
  static constexpr double kMaxUploadCells = 1.25e7;

  /// Validates an upload and stores it: the body is a scene document, or
  /// {"scene": {...}, "files": {"meshes/x.off": "<OFF text>", ...}} when meshes come with it
  /// (binary ones, e.g. STL, under "files_base64" as base64; a multipart/form-data upload is
  /// turned into that form).
  /// \return the id of the new scene.
  /// \throws tauex::Error (invalid_scene, unknown_robot, parse_error) for a bad scene (also
  ///         `workspace` when its box is larger than kMaxUploadCells cells);
  ///         HttpError 409 scene_exists when the id is taken.
  std::string addUpload(const nlohmann::json& body);

  /// Validates a robot upload and stores it: the body is a robot document in tauex's joint-list
  /// format, or {"robot": {...}, "files": {"arm.urdf": "<URDF text>", "meshes/a.stl": "..."}}
  /// where the robot wraps a URDF (its "urdf" names one of the files; meshes are named relative
  /// to the URDF).
  /// \return the id of the new robot.
  /// \throws tauex::Error (invalid_robot, parse_error) naming the field or URDF element;
  ///         HttpError 409 robot_exists when the id is taken.
  std::string addRobotUpload(const nlohmann::json& body);

 private:
  /// Parses an upload; its files are written to a private directory below DATA_DIR/uploads
  /// for the parser and removed afterwards.
  geometry::Scene parseUpload(const nlohmann::json& upload) const;
  /// Parses a robot upload the same way, its files in a private directory.
  robot::RobotModel parseRobotUpload(const nlohmann::json& upload) const;

  /// Computes an uploaded scene's volumes on the worker.
  void computeVolumesLater(const std::string& id);

  Store& store_;
  mutable std::shared_mutex mutex_;
  io::Catalog catalog_;
  std::mutex volumes_mutex_;
  std::map<std::string, geometry::SceneVolumes> volumes_;
  JobPool volume_worker_{1};  ///< last: joined before the members its jobs use go
};

}  // namespace tauex::server
