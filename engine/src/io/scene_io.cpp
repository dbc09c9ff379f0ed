#include "tauex/io/scene_io.hpp"

#include <filesystem>

#include "tauex/geometry/mesh_io.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/json_util.hpp"

namespace tauex::io {

using geometry::Obstacle;
using geometry::Scene;
using geometry::ShapeType;
using nlohmann::json;

namespace {

constexpr auto kBad = ErrorCode::kInvalidScene;

void checkPositive(double v, const std::string& where) {
  TAUEX_CHECK(v > 0, kBad, where, "must be positive");
}

geometry::Aabb readBox(JsonReader r) {
  geometry::Aabb b{r.vec3("min"), r.vec3("max")};
  r.finish();
  TAUEX_CHECK((b.min.array() < b.max.array()).all(), kBad, r.path(),
              "min must be below max on every axis");
  return b;
}

Obstacle readObstacle(JsonReader r, const std::string& base_dir) {
  Obstacle o;
  const std::string type = r.string("type");
  o.name = r.string("name", "");
  o.X_WO = r.pose("pose");
  if (type == "box") {
    o.type = ShapeType::kBox;
    o.size = r.vec3("size");
    TAUEX_CHECK((o.size.array() > 0).all(), kBad, r.pathOf("size"),
                "every extent must be positive");
  } else if (type == "sphere") {
    o.type = ShapeType::kSphere;
    o.radius = r.number("radius");
    checkPositive(o.radius, r.pathOf("radius"));
  } else if (type == "cylinder" || type == "capsule") {
    o.type = type == "cylinder" ? ShapeType::kCylinder : ShapeType::kCapsule;
    o.radius = r.number("radius");
    o.length = r.number("length");
    checkPositive(o.radius, r.pathOf("radius"));
    TAUEX_CHECK(o.length > 0 || (o.type == ShapeType::kCapsule && o.length == 0), kBad,
                r.pathOf("length"), "must be positive");
  } else if (type == "mesh") {
    o.type = ShapeType::kMesh;
    o.mesh_file = r.string("file");
    const double scale = r.number("scale", 1.0);
    checkPositive(scale, r.pathOf("scale"));
    o.mesh_scale = scale;
    const std::string path = (std::filesystem::path(base_dir) / o.mesh_file).string();
    geometry::MeshInfo info;
    o.mesh = geometry::readTriangleMesh(path, scale, r.pathOf("file"), &info);
    TAUEX_CHECK(info.closed, kBad, r.pathOf("file"),
                "mesh '" + o.mesh_file + "' is not closed (obstacles must be solids)");
    o.mesh_volume = info.volume;
  } else {
    throw Error(kBad, r.pathOf("type"),
                "unknown obstacle type '" + type + "' (box, sphere, cylinder, capsule, mesh)");
  }
  r.finish();
  return o;
}

}  // namespace

Scene sceneFromJson(const json& j, const std::string& base_dir) {
  JsonReader r(j, "", kBad);
  r.string("$schema", "");
  Scene s;
  s.id = r.string("id");
  TAUEX_CHECK(!s.id.empty(), kBad, "id", "must not be empty");
  s.name = r.string("name", s.id);
  s.description = r.string("description", "");
  s.robot = r.string("robot", "arm6");
  s.workspace = readBox(r.object("workspace"));
  s.X_WB = r.pose("base");
  TAUEX_CHECK(s.workspace.contains(s.X_WB.translation()), kBad, "base.xyz",
              "the robot base must lie inside the workspace");
  if (r.given("start")) s.start = r.numbers("start");
  if (r.given("safe_region")) {
    JsonReader sr = r.object("safe_region");
    s.safe_region.center = sr.vec3("center", s.X_WB.translation());
    s.safe_region.radius = sr.number("radius");
    checkPositive(s.safe_region.radius, sr.pathOf("radius"));
    sr.finish();
  }
  if (r.given("obstacles")) {
    for (const auto& [item, where] : r.array("obstacles")) {
      s.obstacles.push_back(readObstacle(JsonReader(*item, where, kBad), base_dir));
    }
  }
  if (r.given("coverage_goal")) {
    s.coverage_goal = readBox(r.object("coverage_goal"));
    TAUEX_CHECK(
        s.workspace.contains(s.coverage_goal.min) && s.workspace.contains(s.coverage_goal.max),
        kBad, "coverage_goal", "must lie inside the workspace");
  }
  r.finish();
  return s;
}

Scene loadScene(const std::string& path) {
  return withFileContext(path, [&] {
    const std::string dir = std::filesystem::path(path).parent_path().string();
    return sceneFromJson(readJsonFile(path), dir.empty() ? "." : dir);
  });
}

json sceneToJson(const Scene& s, bool include_mesh_data) {
  json obstacles = json::array();
  for (const Obstacle& o : s.obstacles) {
    json j = {{"type", geometry::shapeTypeName(o.type)}, {"pose", toJson(o.X_WO)}};
    if (!o.name.empty()) j["name"] = o.name;
    switch (o.type) {
      case ShapeType::kBox: j["size"] = toJson(o.size); break;
      case ShapeType::kSphere: j["radius"] = o.radius; break;
      case ShapeType::kCylinder:
      case ShapeType::kCapsule:
        j["radius"] = o.radius;
        j["length"] = o.length;
        break;
      case ShapeType::kMesh: {
        j["file"] = o.mesh_file;
        if (o.mesh_scale != 1.0) j["scale"] = o.mesh_scale;
        if (include_mesh_data) {
          j["mesh"] = {{"vertices", toJson(o.mesh.vertices)}, {"triangles", o.mesh.triangles}};
        }
        break;
      }
    }
    obstacles.push_back(j);
  }
  json out = {{"id", s.id},
              {"name", s.name},
              {"description", s.description},
              {"robot", s.robot},
              {"workspace", {{"min", toJson(s.workspace.min)}, {"max", toJson(s.workspace.max)}}},
              {"base", toJson(s.X_WB)},
              {"start", s.start},
              {"obstacles", obstacles}};
  // A scene read without a safe region has radius 0 (the catalog fills one in); writing that
  // would not read back ("radius: must be positive").
  if (s.safe_region.radius > 0) {
    out["safe_region"] = {{"center", toJson(s.safe_region.center)},
                          {"radius", s.safe_region.radius}};
  }
  if (s.coverage_goal.volume() > 0) {
    out["coverage_goal"] = {{"min", toJson(s.coverage_goal.min)},
                            {"max", toJson(s.coverage_goal.max)}};
  }
  return out;
}

nlohmann::json toJson(const geometry::SceneVolumes& v) {
  return {{"workspace_m3", v.workspace},
          {"free_m3", v.free},
          {"occupied_m3", v.occupied},
          {"resolution_m", v.resolution}};
}

}  // namespace tauex::io
