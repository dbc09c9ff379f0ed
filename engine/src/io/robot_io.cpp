#include "tauex/io/robot_io.hpp"

#include <map>

#include "robot_fields.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/json_util.hpp"
#include "tauex/io/urdf_robot_io.hpp"

namespace tauex::io {

using nlohmann::json;
using robot::Joint;
using robot::RobotDescription;

namespace {

constexpr auto kBad = ErrorCode::kInvalidRobot;

int linkIndex(const std::map<std::string, int>& links, const std::string& name,
              const std::string& where) {
  const auto it = links.find(name);
  TAUEX_CHECK(it != links.end(), kBad, where, "no link named '" + name + "'");
  return it->second;
}

Mat3 readInertia(JsonReader r) {
  const double ixx = r.number("ixx"), iyy = r.number("iyy"), izz = r.number("izz");
  const double ixy = r.number("ixy", 0.0), ixz = r.number("ixz", 0.0), iyz = r.number("iyz", 0.0);
  r.finish();
  Mat3 m;
  m << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  return m;
}

detail::LinkResolver resolverOf(const std::map<std::string, int>& links) {
  return [&links](const std::string& name, const std::string& where) {
    return robot::LinkFrame{linkIndex(links, name, where), Pose::Identity()};
  };
}

// Reads the "sensor" object (link, origin, rows, cols, fields of view, ranges, noise).
robot::SensorSpec readSensor(JsonReader s, const detail::LinkResolver& link) {
  robot::SensorSpec spec;
  spec.mount = link(s.string("link"), s.pathOf("link"));
  spec.mount.X_LF = spec.mount.X_LF * s.pose("origin");
  spec.rows = static_cast<int>(s.integer("rows", 50));
  spec.cols = static_cast<int>(s.integer("cols", 50));
  spec.fov_horizontal = s.number("fov_horizontal", 0.8);
  spec.fov_vertical = s.number("fov_vertical", 0.8);
  spec.min_range = s.number("min_range", 0.05);
  spec.max_range = s.number("max_range", 1.5);
  spec.noise_stddev = s.number("noise_stddev", 0.0);
  s.finish();
  return spec;
}

}  // namespace

namespace detail {

void readSharedFields(JsonReader& r, const LinkResolver& link, robot::RobotDescription& d) {
  d.sensor = readSensor(r.object("sensor"), link);
  d.home = r.numbers("home");
  d.safe_region_radius = r.number("safe_region_radius", d.safe_region_radius);
  if (!r.given("self_collision_ignore")) return;
  for (const auto& [pair, where] : r.array("self_collision_ignore")) {
    TAUEX_CHECK(
        pair->is_array() && pair->size() == 2 && (*pair)[0].is_string() && (*pair)[1].is_string(),
        kBad, where, "must be a pair of link names");
    d.self_collision_ignore.emplace_back(link((*pair)[0].get<std::string>(), where).joint,
                                         link((*pair)[1].get<std::string>(), where).joint);
  }
}

robot::LinkFrame readLinkFrame(JsonReader r, const LinkResolver& link) {
  robot::LinkFrame f = link(r.string("link"), r.pathOf("link"));
  f.X_LF = f.X_LF * r.pose("origin");
  r.finish();
  return f;
}

robot::Capsule readCapsule(JsonReader cr) {
  const std::string type = cr.string("type", "capsule");
  TAUEX_CHECK(type == "capsule", kBad, cr.pathOf("type"),
              "only capsules are supported as link geometry");
  robot::Capsule c;
  c.p0 = cr.vec3("from");
  c.p1 = cr.vec3("to");
  c.radius = cr.number("radius");
  cr.finish();
  return c;
}

}  // namespace detail

robot::RobotModel robotFromJson(const json& j) {
  JsonReader r(j, "", kBad);
  r.string("$schema", "");
  RobotDescription d;
  d.id = r.string("id");
  d.name = r.string("name", d.id);
  d.description = r.string("description", "");
  std::map<std::string, int> links;
  for (const auto& [item, where] : r.array("joints")) {
    JsonReader jr(*item, where, kBad);
    Joint jt;
    jt.name = jr.string("name");
    const int index = static_cast<int>(d.joints.size());
    const std::string parent = jr.string("parent", index == 0 ? "base" : d.joints.back().link_name);
    jt.parent = parent == "base" ? -1 : linkIndex(links, parent, jr.pathOf("parent"));
    jt.X_PJ = jr.pose("origin");
    jt.axis = jr.vec3("axis");
    JsonReader lim = jr.object("limits");
    const std::vector<double> pos = lim.numbers("position");
    TAUEX_CHECK(pos.size() == 2, kBad, lim.pathOf("position"), "must be [min, max]");
    jt.position_min = pos[0];
    jt.position_max = pos[1];
    jt.velocity_max = lim.number("velocity");
    jt.torque_max = lim.number("torque");
    lim.finish();
    jt.fixed = jr.boolean("fixed", false);
    jt.fixed_position = jr.number("fixed_position", 0.0);
    JsonReader lk = jr.object("link");
    jt.link_name = lk.string("name");
    jt.inertia.mass = lk.number("mass");
    jt.inertia.com = lk.vec3("com", Vec3::Zero());
    jt.inertia.inertia_com = readInertia(lk.object("inertia"));
    if (lk.given("collision")) {
      for (const auto& [cap, cwhere] : lk.array("collision")) {
        jt.collision.push_back(detail::readCapsule(JsonReader(*cap, cwhere, kBad)));
      }
    }
    lk.finish();
    jr.finish();
    TAUEX_CHECK(links.emplace(jt.link_name, index).second, kBad, lk.pathOf("name"),
                "duplicate link name '" + jt.link_name + "'");
    d.joints.push_back(std::move(jt));
  }
  d.tool = detail::readLinkFrame(r.object("tool"), resolverOf(links));
  detail::readSharedFields(r, resolverOf(links), d);
  r.finish();
  return robot::RobotModel(std::move(d));
}

robot::RobotModel loadRobot(const std::string& path) {
  return withFileContext(path, [&] {
    const json j = readJsonFile(path);
    if (isUrdfWrapper(j)) return robotFromUrdfFile(j, path);
    return robotFromJson(j);
  });
}

json robotToJson(const robot::RobotModel& model) {
  const RobotDescription& d = model.data();
  json joints = json::array();
  for (const Joint& jt : d.joints) {
    json collision = json::array();
    for (const auto& c : jt.collision) {
      collision.push_back({{"type", "capsule"},
                           {"from", toJson(c.p0)},
                           {"to", toJson(c.p1)},
                           {"radius", c.radius}});
    }
    const Mat3& I = jt.inertia.inertia_com;
    json j = {{"name", jt.name},
              {"parent",
               jt.parent < 0 ? "base" : d.joints[static_cast<std::size_t>(jt.parent)].link_name},
              {"origin", toJson(jt.X_PJ)},
              {"axis", toJson(jt.axis)},
              {"limits",
               {{"position", {jt.position_min, jt.position_max}},
                {"velocity", jt.velocity_max},
                {"torque", jt.torque_max}}},
              {"fixed", jt.fixed},
              {"link",
               {{"name", jt.link_name},
                {"mass", jt.inertia.mass},
                {"com", toJson(jt.inertia.com)},
                {"inertia",
                 {{"ixx", I(0, 0)},
                  {"iyy", I(1, 1)},
                  {"izz", I(2, 2)},
                  {"ixy", I(0, 1)},
                  {"ixz", I(0, 2)},
                  {"iyz", I(1, 2)}}},
                {"collision", collision}}}};
    if (jt.fixed) j["fixed_position"] = jt.fixed_position;
    joints.push_back(j);
  }
  auto linkName = [&](int joint) {
    return d.joints[static_cast<std::size_t>(joint)].link_name;
  };
  json ignore = json::array();
  for (const auto& [a, b] : d.self_collision_ignore) ignore.push_back({linkName(a), linkName(b)});
  const auto& s = d.sensor;
  return {{"id", d.id},
          {"name", d.name},
          {"description", d.description},
          {"joints", joints},
          {"tool", {{"link", linkName(d.tool.joint)}, {"origin", toJson(d.tool.X_LF)}}},
          {"sensor",
           {{"link", linkName(s.mount.joint)},
            {"origin", toJson(s.mount.X_LF)},
            {"rows", s.rows},
            {"cols", s.cols},
            {"fov_horizontal", s.fov_horizontal},
            {"fov_vertical", s.fov_vertical},
            {"min_range", s.min_range},
            {"max_range", s.max_range},
            {"noise_stddev", s.noise_stddev}}},
          {"home", d.home},
          {"safe_region_radius", d.safe_region_radius},
          {"self_collision_ignore", ignore}};
}

}  // namespace tauex::io
