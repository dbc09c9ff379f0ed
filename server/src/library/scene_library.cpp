#include "library/scene_library.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "http/multipart.hpp"
#include "http/problem.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/io/run_request_io.hpp"
#include "tauex/io/scene_io.hpp"
#include "tauex/io/urdf_robot_io.hpp"

namespace tauex::server {

namespace fs = std::filesystem;

namespace {

// The characters of upload ids; file names may also have '.' and '/'.
constexpr const char* kIdChars = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-";

// A relative path of those characters whose every segment is a name (not empty, "." or "..").
bool safeFileName(const std::string& name) {
  const std::string segments = "/" + name + "/";
  return !name.empty() && name.size() <= 200 &&
         name.find_first_not_of(std::string(kIdChars) + "./") == std::string::npos &&
         segments.find("//") == std::string::npos && segments.find("/./") == std::string::npos &&
         segments.find("/../") == std::string::npos;
}

bool safeId(const std::string& id) {
  return !id.empty() && id.size() <= 64 && id.find_first_not_of(kIdChars) == std::string::npos;
}

// A private directory below DATA_DIR/uploads for the files of one upload, removed when done.
class UploadDir {
 public:
  explicit UploadDir(const std::string& data_dir) {
    static std::atomic<unsigned long> counter{0};
    dir_ = fs::path(data_dir) / "uploads" /
           (std::to_string(::getpid()) + "-" + std::to_string(++counter));
    std::error_code ec;
    fs::create_directories(dir_, ec);
  }
  UploadDir(const UploadDir&) = delete;
  UploadDir& operator=(const UploadDir&) = delete;
  ~UploadDir() {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  const fs::path& path() const { return dir_; }

  // Writes {"name": "text", ...} (`key` "files") or {"name": "base64 bytes", ...} (`key`
  // "files_base64"); names are checked to stay inside the directory.
  void write(const nlohmann::json& files, ErrorCode code, const std::string& key = "files") const {
    const bool base64 = key == "files_base64";
    const char* what = base64 ? "the file's bytes in base64" : "the file's text";
    TAUEX_CHECK(files.is_object(), code, key, std::string("must map file names to ") + what);
    for (const auto& [name, text] : files.items()) {
      const std::string where = key + "." + name;
      TAUEX_CHECK(safeFileName(name), code, where,
                  "file names are relative paths of letters, digits, '_', '-', '.'");
      TAUEX_CHECK(text.is_string(), code, where, std::string("must be ") + what);
      std::error_code ec;
      fs::create_directories((dir_ / name).parent_path(), ec);
      const std::string& value = text.get_ref<const std::string&>();
      io::writeTextFile((dir_ / name).string(), base64 ? base64Decode(value, where) : value);
    }
  }

 private:
  fs::path dir_;
};

// The document of an upload of a `kind` ("scene" or "robot"): the upload itself, or its `kind`
// member when the upload wraps it with 'files' and 'files_base64', which are written to `dir`.
const nlohmann::json& uploadDocument(const nlohmann::json& upload, const std::string& kind,
                                     ErrorCode code, const UploadDir& dir) {
  const bool wrapped = upload.is_object() && upload.contains(kind);
  const nlohmann::json& doc = wrapped ? upload.at(kind) : upload;
  TAUEX_CHECK(doc.is_object(), code, wrapped ? kind : "", "a " + kind + " must be a JSON object");
  if (doc.contains("id") && doc.at("id").is_string()) {
    TAUEX_CHECK(safeId(doc.at("id").get<std::string>()), code, "id",
                "must be 1 to 64 letters, digits, '_' or '-'");
  }
  if (!wrapped) return doc;
  for (const auto& [key, value] : upload.items()) {
    TAUEX_CHECK(
        key == kind || key == "files" || key == "files_base64", code, key,
        "unknown key (an upload has '" + kind + "' and optionally 'files', 'files_base64')");
  }
  if (upload.contains("files_base64")) dir.write(upload.at("files_base64"), code, "files_base64");
  if (upload.contains("files")) dir.write(upload.at("files"), code);
  return doc;
}

std::string cellCount(double cells) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", cells);
  return text;
}

}  // namespace

SceneLibrary::SceneLibrary(const std::string& scenes_dir, Store& store)
    : store_(store), catalog_(io::Catalog::load(scenes_dir)) {
  for (const auto& message : catalog_.skipped()) {
    std::cerr << "tauex serve: warning: " << message << "\n";
  }
  // Robots before scenes: an uploaded scene may be made for an uploaded robot.
  for (const auto& [id, upload] : store_.uploads("robots")) {
    if (catalog_.hasRobot(id)) continue;
    catalog_.addRobot(parseRobotUpload(upload));
  }
  for (const auto& [id, upload] : store_.uploads("scenes")) {
    if (catalog_.hasScene(id)) continue;
    catalog_.addScene(parseUpload(upload), "upload:" + id, false);
    computeVolumesLater(id);
  }
}

void SceneLibrary::computeVolumesLater(const std::string& id) {
  volume_worker_.submit([this, id] {
    const io::SceneEntry entry = scene(id);
    const geometry::SceneVolumes v = geometry::sceneVolumes(*entry.scene);
    std::lock_guard<std::mutex> lock(volumes_mutex_);
    volumes_[id] = v;
  });
}

std::shared_ptr<const robot::RobotModel> SceneLibrary::robot(const std::string& id) const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return catalog_.robot(id);
}

io::SceneEntry SceneLibrary::scene(const std::string& id) const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return catalog_.scene(id);
}

std::vector<std::shared_ptr<const robot::RobotModel>> SceneLibrary::robots() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return catalog_.robots();
}

std::vector<io::SceneEntry> SceneLibrary::scenes() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return catalog_.scenes();
}

RunRequest SceneLibrary::runRequest(const nlohmann::json& body,
                                    const std::vector<AlgorithmInfo>& algorithms) const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return io::runRequestFromJson(body, catalog_, algorithms);
}

std::optional<geometry::SceneVolumes> SceneLibrary::volumes(const std::string& id) {
  const io::SceneEntry entry = scene(id);
  {
    std::lock_guard<std::mutex> lock(volumes_mutex_);
    const auto it = volumes_.find(id);
    if (it != volumes_.end()) return it->second;
  }
  if (!entry.builtin) return std::nullopt;  // on the worker
  const geometry::SceneVolumes v = geometry::sceneVolumes(*entry.scene);
  std::lock_guard<std::mutex> lock(volumes_mutex_);
  volumes_[id] = v;
  return v;
}

geometry::Scene SceneLibrary::parseUpload(const nlohmann::json& upload) const {
  // Mesh files are written to a private directory, read, and removed: the scene keeps its
  // meshes in memory, and the stored upload rebuilds them after a restart.
  const UploadDir dir(store_.dataDir());
  const nlohmann::json& doc = uploadDocument(upload, "scene", ErrorCode::kInvalidScene, dir);
  // An upload's meshes are its own files: a mesh path that is absolute or climbs out with ".."
  // would make the server read a file of its machine.
  if (doc.contains("obstacles") && doc.at("obstacles").is_array()) {
    const nlohmann::json& obstacles = doc.at("obstacles");
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const nlohmann::json& o = obstacles[i];
      if (!o.is_object() || !o.contains("file") || !o.at("file").is_string()) continue;
      TAUEX_CHECK(safeFileName(o.at("file").get<std::string>()), ErrorCode::kInvalidScene,
                  "obstacles[" + std::to_string(i) + "].file",
                  "an uploaded mesh is a relative path of letters, digits, '_', '-', '.' "
                  "(its text under 'files')");
    }
  }
  return io::sceneFromJson(doc, dir.path().string());
}

std::string SceneLibrary::addUpload(const nlohmann::json& body) {
  geometry::Scene scene = parseUpload(body);
  const std::string id = scene.id;
  // The cell count from the extents, in floating point (no int overflow), before any grid.
  double cells = 1;
  for (int i = 0; i < 3; ++i) {
    const double extent = scene.workspace.max[i] - scene.workspace.min[i];
    TAUEX_CHECK(std::isfinite(extent) && extent > 0, ErrorCode::kInvalidScene, "workspace",
                "must be a box of finite, positive extent");
    cells *= std::ceil(extent / 0.04);
  }
  TAUEX_CHECK(cells <= kMaxUploadCells, ErrorCode::kInvalidScene, "workspace",
              "is too large: " + cellCount(cells) + " cells of 0.04 m (at most " +
                  cellCount(kMaxUploadCells) + ")");
  std::unique_lock<std::shared_mutex> lock(mutex_);
  // The whole scene is checked, against its robot too, before its id is: a bad upload is
  // told what is wrong with it even when its id is taken.
  catalog_.checkScene(scene);
  if (catalog_.hasScene(id)) {
    throw HttpError(409, "scene_exists",
                    "a " + std::string(catalog_.scene(id).builtin ? "built-in" : "stored") +
                        " scene with id '" + id + "' exists already",
                    {{"id", "already taken"}});
  }
  store_.putUpload("scenes", id, body);
  catalog_.addScene(std::move(scene), "upload:" + id, false);
  lock.unlock();
  computeVolumesLater(id);
  return id;
}

robot::RobotModel SceneLibrary::parseRobotUpload(const nlohmann::json& upload) const {
  constexpr auto kBad = ErrorCode::kInvalidRobot;
  const UploadDir dir(store_.dataDir());
  const nlohmann::json& doc = uploadDocument(upload, "robot", kBad, dir);
  if (!io::isUrdfWrapper(doc)) return io::robotFromJson(doc);
  // The URDF and its meshes are the upload's own files: no absolute paths, no "..".
  const nlohmann::json& urdf = doc.at("urdf");
  TAUEX_CHECK(urdf.is_string() && safeFileName(urdf.get<std::string>()), kBad, "urdf",
              "names the URDF among the uploaded 'files' (a relative path)");
  TAUEX_CHECK(fs::is_regular_file(dir.path() / urdf.get<std::string>()), kBad, "urdf",
              "no uploaded file '" + urdf.get<std::string>() + "' (give its text under 'files')");
  const fs::path urdf_dir = (dir.path() / urdf.get<std::string>()).parent_path();
  const io::MeshVertexLoader files_only = [urdf_dir](const std::string& name,
                                                     const std::string& where) {
    TAUEX_CHECK(safeFileName(name), ErrorCode::kInvalidRobot, where,
                "an uploaded mesh is named relative to the URDF (letters, digits, '_', '-', '.')");
    return io::meshFilesBelow(urdf_dir.string())(name, where);
  };
  return io::robotFromUrdf(doc, io::readTextFile((dir.path() / urdf.get<std::string>()).string()),
                           files_only);
}

std::string SceneLibrary::addRobotUpload(const nlohmann::json& body) {
  robot::RobotModel model = parseRobotUpload(body);
  const std::string id = model.id();
  std::unique_lock<std::shared_mutex> lock(mutex_);
  if (catalog_.hasRobot(id)) {
    throw HttpError(409, "robot_exists", "a robot with id '" + id + "' exists already",
                    {{"id", "already taken"}});
  }
  catalog_.addRobot(std::move(model));
  store_.putUpload("robots", id, body);
  return id;
}

}  // namespace tauex::server
