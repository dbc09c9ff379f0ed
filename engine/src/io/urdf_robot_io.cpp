#include "tauex/io/urdf_robot_io.hpp"

#include <filesystem>

#include "robot_fields.hpp"
#include "tauex/geometry/mesh_io.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/json_util.hpp"

namespace tauex::io {

using nlohmann::json;

namespace {

constexpr auto kBad = ErrorCode::kInvalidRobot;
namespace fs = std::filesystem;

UrdfImportOptions readOptions(JsonReader& r) {
  UrdfImportOptions o;
  if (r.given("held_joints")) {
    const json& held = r.raw("held_joints");
    TAUEX_CHECK(held.is_object(), kBad, "held_joints", "must map joint names to positions");
    for (const auto& [name, value] : held.items()) {
      TAUEX_CHECK(value.is_number(), kBad, "held_joints." + name, "must be a number");
      o.held_joints[name] = value.get<double>();
    }
  }
  if (r.given("planning_limits")) {
    const json& lim = r.raw("planning_limits");
    TAUEX_CHECK(lim.is_object(), kBad, "planning_limits", "must map joint names to [min, max]");
    for (const auto& [name, value] : lim.items()) {
      TAUEX_CHECK(
          value.is_array() && value.size() == 2 && value[0].is_number() && value[1].is_number(),
          kBad, "planning_limits." + name, "must be [min, max] in rad");
      o.planning_limits[name] = {value[0].get<double>(), value[1].get<double>()};
    }
  }
  if (r.given("capsules")) {
    const json& caps = r.raw("capsules");
    TAUEX_CHECK(caps.is_object(), kBad, "capsules", "must map link names to capsule lists");
    for (const auto& [name, list] : caps.items()) {
      const std::string where = "capsules." + name;
      TAUEX_CHECK(list.is_array(), kBad, where, "must be a list of capsules");
      auto& out = o.capsules[name];
      for (std::size_t i = 0; i < list.size(); ++i) {
        out.push_back(
            detail::readCapsule(JsonReader(list[i], where + "[" + std::to_string(i) + "]", kBad)));
      }
    }
  }
  return o;
}

}  // namespace

bool isUrdfWrapper(const json& j) {
  return j.is_object() && j.contains("urdf");
}

robot::RobotModel robotFromUrdf(const json& wrapper, const std::string& urdf_xml,
                                const MeshVertexLoader& meshes) {
  JsonReader r(wrapper, "", kBad);
  r.string("$schema", "");
  r.string("urdf");
  UrdfImportOptions options = readOptions(r);
  options.mesh_vertices = meshes;
  UrdfChain chain = importUrdf(urdf_xml, options);

  robot::RobotDescription d;
  d.id = r.string("id");
  d.name = r.string("name", chain.name.empty() ? d.id : chain.name);
  d.description = r.string("description", "");
  d.joints = std::move(chain.joints);
  const detail::LinkResolver link = [&chain](const std::string& name, const std::string& where) {
    const auto it = chain.links.find(name);
    TAUEX_CHECK(it != chain.links.end(), kBad, where, "the URDF has no link '" + name + "'");
    TAUEX_CHECK(it->second.joint >= 0, kBad, where,
                "link '" + name + "' belongs to the fixed base, not to a moving link");
    return it->second;
  };
  if (r.given("tool")) {
    d.tool = detail::readLinkFrame(r.object("tool"), link);
  } else {
    d.tool = robot::LinkFrame{static_cast<int>(d.joints.size()) - 1, Pose::Identity()};
  }
  detail::readSharedFields(r, link, d);
  r.finish();
  return robot::RobotModel(std::move(d));
}

MeshVertexLoader meshFilesBelow(const std::string& dir) {
  return [dir](const std::string& filename, const std::string& where) {
    TAUEX_CHECK(filename.rfind("package://", 0) != 0, kBad, where,
                "package:// URIs cannot be resolved: name the mesh relative to the URDF file");
    const std::string name = filename.rfind("file://", 0) == 0 ? filename.substr(7) : filename;
    const fs::path path = fs::path(name).is_absolute() ? fs::path(name) : fs::path(dir) / name;
    TAUEX_CHECK(fs::is_regular_file(path), kBad, where, "mesh file not found: " + path.string());
    geometry::TriangleMesh mesh;
    try {
      mesh = geometry::readTriangleMesh(path.string(), 1.0, where);
    } catch (const Error& e) {
      // The mesh reader speaks of scenes; here the mesh belongs to a robot.
      throw Error(kBad, where, e.detail());
    }
    return mesh.vertices;
  };
}

robot::RobotModel robotFromUrdfFile(const json& wrapper, const std::string& wrapper_path) {
  TAUEX_CHECK(wrapper.is_object() && wrapper.contains("urdf") && wrapper.at("urdf").is_string(),
              kBad, "urdf", "must name the URDF file");
  const fs::path base = fs::path(wrapper_path).parent_path();
  const fs::path urdf = base / wrapper.at("urdf").get<std::string>();
  const std::string xml = withFileContext(wrapper_path, [&] {
    TAUEX_CHECK(fs::is_regular_file(urdf), kBad, "urdf", "no such file: " + urdf.string());
    return readTextFile(urdf.string());
  });
  return robotFromUrdf(wrapper, xml, meshFilesBelow(urdf.parent_path().string()));
}

}  // namespace tauex::io
