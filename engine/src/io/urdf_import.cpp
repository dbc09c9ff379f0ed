#include "tauex/io/urdf_import.hpp"

#include <cmath>
#include <mutex>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "tauex/core/error.hpp"
#include "tauex/robot/capsule_fit.hpp"

namespace tauex::io {

using robot::Capsule;
using robot::Joint;
using robot::LinkFrame;
using robot::LinkInertia;

namespace {

constexpr auto kBad = ErrorCode::kInvalidRobot;

std::string linkWhere(const std::string& name) {
  return "link '" + name + "'";
}

std::string jointWhere(const std::string& name) {
  return "joint '" + name + "'";
}

// urdfdom reports what is wrong through console_bridge; the first error it logs is the message
// the caller sees. console_bridge's handler is process-global, hence the lock.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error_.empty()) {
      first_error_ = text;
    }
  }
  const std::string& firstError() const { return first_error_; }

 private:
  std::string first_error_;
};

urdf::ModelInterfaceSharedPtr parse(const std::string& xml) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  CapturingOutputHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  std::string thrown;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    thrown = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    std::string why = !thrown.empty() ? thrown : handler.firstError();
    if (why.empty()) why = "not a URDF document";
    throw Error(kBad, "urdf", why);
  }
  return model;
}

Pose toPose(const urdf::Pose& p) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  X.linear() = Quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().matrix();
  return X;
}

Vec3 toVec3(const urdf::Vector3& v) {
  return {v.x, v.y, v.z};
}

// Mass properties of `link`, in the frame A that the link is posed in by X_AL.
LinkInertia inertiaIn(const urdf::Link& link, const Pose& X_AL) {
  const urdf::Inertial& in = *link.inertial;
  const std::string where = linkWhere(link.name) + " <inertial>";
  TAUEX_CHECK(std::isfinite(in.mass) && in.mass > 0, kBad, where + " <mass>",
              "mass must be positive");
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  TAUEX_CHECK(I.allFinite(), kBad, where + " <inertia>", "must be finite");
  const Pose X_AI = X_AL * toPose(in.origin);
  LinkInertia out;
  out.mass = in.mass;
  out.com = X_AI.translation();
  out.inertia_com = X_AI.linear() * I * X_AI.linear().transpose();
  return out;
}

Mat3 shiftToPoint(double mass, const Vec3& d) {
  return mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}

// Combines two bodies' mass properties given in the same frame (parallel-axis theorem).
LinkInertia combine(const LinkInertia& a, const LinkInertia& b) {
  LinkInertia c;
  c.mass = a.mass + b.mass;
  c.com = (a.mass * a.com + b.mass * b.com) / c.mass;
  c.inertia_com = a.inertia_com + shiftToPoint(a.mass, a.com - c.com) + b.inertia_com +
                  shiftToPoint(b.mass, b.com - c.com);
  c.inertia_com = 0.5 * (c.inertia_com + c.inertia_com.transpose());
  return c;
}

// Where one URDF link is attached in the chain being built.
struct Attachment {
  int joint = -1;                // tauex link (index of its joint), -1 = the base
  Pose X_AL = Pose::Identity();  // the URDF link's frame in that tauex link's frame
};

class Importer {
 public:
  Importer(const urdf::ModelInterface& model, const UrdfImportOptions& options)
      : model_(model), options_(options) {}

  UrdfChain run() {
    const urdf::LinkConstSharedPtr root = model_.getRoot();
    TAUEX_CHECK(root != nullptr, kBad, "urdf", "the URDF has no root link");
    chain_.name = model_.getName();
    chain_.root_link = root->name;
    for (const auto& [name, unused] : options_.held_joints) {
      TAUEX_CHECK(model_.getJoint(name) != nullptr, kBad, jointWhere(name),
                  "is held fixed but the URDF has no such joint");
    }
    for (const auto& [name, unused] : options_.planning_limits) {
      TAUEX_CHECK(model_.getJoint(name) != nullptr, kBad, jointWhere(name),
                  "has planning limits but the URDF has no such joint");
    }
    for (const auto& [name, unused] : options_.capsules) {
      TAUEX_CHECK(model_.getLink(name) != nullptr, kBad, linkWhere(name),
                  "has explicit capsules but the URDF has no such link");
    }
    visit(*root, Attachment{});
    TAUEX_CHECK(!chain_.joints.empty(), kBad, "urdf",
                "the URDF has no revolute or continuous joint to plan with");
    return std::move(chain_);
  }

 private:
  void visit(const urdf::Link& link, const Attachment& at) {
    TAUEX_CHECK(chain_.links.emplace(link.name, LinkFrame{at.joint, at.X_AL}).second, kBad,
                linkWhere(link.name),
                "is reached twice from the root (a closed chain): only serial chains are "
                "supported");
    if (at.joint >= 0) addCollision(link, at);
    const urdf::Joint* moving_child = nullptr;
    for (const auto& joint : link.child_joints) {
      const urdf::LinkConstSharedPtr child = model_.getLink(joint->child_link_name);
      TAUEX_CHECK(child != nullptr, kBad, jointWhere(joint->name),
                  "its child link '" + joint->child_link_name + "' does not exist");
      const Pose X_PJ = at.X_AL * toPose(joint->parent_to_joint_origin_transform);
      const auto held = options_.held_joints.find(joint->name);
      if (joint->type == urdf::Joint::FIXED || held != options_.held_joints.end()) {
        const double q = held != options_.held_joints.end() ? held->second : 0.0;
        const Attachment child_at{at.joint, X_PJ * heldMotion(*joint, q)};
        // Frames without mass (tool flanges, sensor frames) carry nothing to fold.
        if (at.joint >= 0 && child->inertial && child->inertial->mass != 0.0) {
          LinkInertia& target = chain_.joints[static_cast<std::size_t>(at.joint)].inertia;
          target = combine(target, inertiaIn(*child, child_at.X_AL));
        }
        visit(*child, child_at);
        continue;
      }
      checkJointType(*joint);
      if (moving_child != nullptr) {
        throw Error(kBad, jointWhere(joint->name),
                    "the chain branches at link '" + link.name + "' into joints '" +
                        moving_child->name + "' and '" + joint->name +
                        "': only serial chains (one end effector) are supported");
      }
      moving_child = joint.get();
      // Every joint found below a folded branch must also be this link's only moving child.
      const int index = addJoint(*joint, *child, at.joint, X_PJ);
      visit(*child, Attachment{index, Pose::Identity()});
    }
    if (moving_child != nullptr) {
      const auto [it, fresh] = branch_owner_.emplace(at.joint, moving_child->name);
      TAUEX_CHECK(fresh || it->second == moving_child->name, kBad, jointWhere(moving_child->name),
                  "the chain branches into joints '" + it->second + "' and '" + moving_child->name +
                      "': only serial chains (one end effector) are supported");
    }
  }

  static Pose heldMotion(const urdf::Joint& joint, double q) {
    Pose X = Pose::Identity();
    const Vec3 axis = toVec3(joint.axis);
    switch (joint.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        X.linear() = Eigen::AngleAxisd(q, axis.normalized()).toRotationMatrix();
        break;
      case urdf::Joint::PRISMATIC: X.translation() = q * axis.normalized(); break;
      case urdf::Joint::FIXED: break;
      default:
        throw Error(kBad, jointWhere(joint.name),
                    "only revolute, continuous, prismatic and fixed joints can be held fixed");
    }
    return X;
  }

  static void checkJointType(const urdf::Joint& joint) {
    const char* type = nullptr;
    switch (joint.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: return;
      case urdf::Joint::PRISMATIC: type = "prismatic"; break;
      case urdf::Joint::FLOATING: type = "floating"; break;
      case urdf::Joint::PLANAR: type = "planar"; break;
      default: type = "unknown"; break;
    }
    throw Error(kBad, jointWhere(joint.name),
                std::string("type '") + type +
                    "' is not supported (revolute, continuous and fixed joints only; a "
                    "gripper's joints can be held fixed by the robot file)");
  }

  int addJoint(const urdf::Joint& uj, const urdf::Link& child, int parent, const Pose& X_PJ) {
    const std::string where = jointWhere(uj.name);
    Joint j;
    j.name = uj.name;
    j.parent = parent;
    j.X_PJ = X_PJ;
    j.axis = toVec3(uj.axis);
    TAUEX_CHECK(j.axis.allFinite() && j.axis.norm() > 1e-9, kBad, where + " <axis>",
                "must be a non-zero vector");
    j.axis.normalize();
    TAUEX_CHECK(uj.limits != nullptr, kBad, where + " <limit>",
                "velocity and effort limits are required");
    const urdf::JointLimits& lim = *uj.limits;
    TAUEX_CHECK(std::isfinite(lim.velocity) && lim.velocity > 0, kBad, where + " <limit velocity>",
                "must be positive");
    TAUEX_CHECK(std::isfinite(lim.effort) && lim.effort > 0, kBad, where + " <limit effort>",
                "must be positive");
    j.velocity_max = lim.velocity;
    j.torque_max = lim.effort;
    const auto planning = options_.planning_limits.find(uj.name);
    if (uj.type == urdf::Joint::CONTINUOUS) {
      TAUEX_CHECK(planning != options_.planning_limits.end(), kBad, where,
                  "is continuous: the robot file must give it finite planning limits");
    } else {
      TAUEX_CHECK(std::isfinite(lim.lower) && std::isfinite(lim.upper) && lim.lower < lim.upper,
                  kBad, where + " <limit lower/upper>", "must be finite with lower < upper");
    }
    j.position_min = lim.lower;
    j.position_max = lim.upper;
    if (planning != options_.planning_limits.end()) {
      const auto [lo, hi] = planning->second;
      TAUEX_CHECK(std::isfinite(lo) && std::isfinite(hi) && lo < hi, kBad,
                  "planning_limits." + uj.name, "must be finite with min < max");
      if (uj.type != urdf::Joint::CONTINUOUS) {
        TAUEX_CHECK(lo >= lim.lower - 1e-12 && hi <= lim.upper + 1e-12, kBad,
                    "planning_limits." + uj.name, "must lie within the URDF limits");
      }
      j.position_min = lo;
      j.position_max = hi;
    }
    j.link_name = child.name;
    TAUEX_CHECK(child.inertial != nullptr, kBad, linkWhere(child.name),
                "has no <inertial>: every link moved by a joint needs its mass properties");
    j.inertia = inertiaIn(child, Pose::Identity());
    chain_.joints.push_back(std::move(j));
    return static_cast<int>(chain_.joints.size()) - 1;
  }

  void addCollision(const urdf::Link& link, const Attachment& at) {
    std::vector<Capsule>& out = chain_.joints[static_cast<std::size_t>(at.joint)].collision;
    const auto explicit_caps = options_.capsules.find(link.name);
    if (explicit_caps != options_.capsules.end()) {
      for (const Capsule& c : explicit_caps->second) out.push_back(transformCapsule(at.X_AL, c));
      return;
    }
    for (std::size_t i = 0; i < link.collision_array.size(); ++i) {
      const urdf::Collision& col = *link.collision_array[i];
      const std::string where = linkWhere(link.name) + " <collision> " + std::to_string(i);
      TAUEX_CHECK(col.geometry != nullptr, kBad, where, "has no geometry");
      out.push_back(fit(*col.geometry, at.X_AL * toPose(col.origin), where));
    }
  }

  Capsule fit(const urdf::Geometry& g, const Pose& X_LG, const std::string& where) const {
    switch (g.type) {
      case urdf::Geometry::SPHERE: {
        const auto& s = static_cast<const urdf::Sphere&>(g);
        checkSize(s.radius, where + " <sphere radius>");
        return robot::capsuleOfSphere(X_LG, s.radius);
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        checkSize(c.radius, where + " <cylinder radius>");
        TAUEX_CHECK(std::isfinite(c.length) && c.length >= 0, kBad, where + " <cylinder length>",
                    "must be non-negative");
        return robot::capsuleOfCylinder(X_LG, c.radius, c.length);
      }
      case urdf::Geometry::BOX: {
        const Vec3 size = toVec3(static_cast<const urdf::Box&>(g).dim);
        TAUEX_CHECK(size.allFinite() && size.minCoeff() >= 0 && size.maxCoeff() > 0, kBad,
                    where + " <box size>", "must be non-negative and not all zero");
        return robot::capsuleOfBox(X_LG, size);
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(g);
        const std::string mwhere = where + " <mesh filename='" + m.filename + "'>";
        TAUEX_CHECK(static_cast<bool>(options_.mesh_vertices), kBad, mwhere,
                    "meshes cannot be read here (no mesh files were given)");
        std::vector<Vec3> points = options_.mesh_vertices(m.filename, mwhere);
        TAUEX_CHECK(!points.empty(), kBad, mwhere, "the mesh has no vertices");
        const Vec3 scale = toVec3(m.scale);
        for (Vec3& p : points) p = X_LG * p.cwiseProduct(scale);
        return robot::boundingCapsule(points);
      }
    }
    throw Error(kBad, where, "unknown geometry type");
  }

  static void checkSize(double r, const std::string& where) {
    TAUEX_CHECK(std::isfinite(r) && r > 0, kBad, where, "must be positive");
  }

  const urdf::ModelInterface& model_;
  const UrdfImportOptions& options_;
  UrdfChain chain_;
  std::map<int, std::string> branch_owner_;
};

}  // namespace

UrdfChain importUrdf(const std::string& xml, const UrdfImportOptions& options) {
  const urdf::ModelInterfaceSharedPtr model = parse(xml);
  return Importer(*model, options).run();
}

}  // namespace tauex::io
