#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tauex/core/error.hpp"
#include "tauex/core/types.hpp"

namespace tauex::robot {

/// A capsule: the set of points within `radius` [m] of the segment p0–p1, given in a link frame.
struct Capsule {
  Vec3 p0 = Vec3::Zero();  ///< segment start [m], link frame
  Vec3 p1 = Vec3::Zero();  ///< segment end [m], link frame
  double radius = 0.0;     ///< [m]
};

/// Mass properties of a link. The inertia is about the centre of mass, in link-frame axes
/// (the usual datasheet convention; Simbody wants it about the body origin, so the Simbody
/// model shifts it).
struct LinkInertia {
  double mass = 0.0;                ///< [kg]
  Vec3 com = Vec3::Zero();          ///< centre of mass [m], link frame
  Mat3 inertia_com = Mat3::Zero();  ///< [kg·m²] about the centre of mass, link axes
};

/// One revolute joint and the link it moves. The link frame L is the joint frame J rotated by
/// the joint angle q about `axis`: X_PL(q) = X_PJ · Rot(axis, q), where P is the parent link
/// frame (the robot base frame B for the first joint).
struct Joint {
  std::string name;
  int parent = -1;               ///< index of the parent joint (its link), -1 = the base
  Pose X_PJ = Pose::Identity();  ///< joint frame in the parent link frame at q = 0
  Vec3 axis = Vec3::UnitZ();     ///< unit rotation axis in the joint frame
  double position_min = 0.0;     ///< [rad]
  double position_max = 0.0;     ///< [rad]
  double velocity_max = 0.0;     ///< [rad/s]
  double torque_max = 0.0;       ///< [N·m]
  bool fixed = false;            ///< held at `fixed_position` for planning and dynamics
  double fixed_position = 0.0;   ///< [rad], used when `fixed`
  std::string link_name;
  LinkInertia inertia;
  std::vector<Capsule> collision;  ///< collision geometry of the link, link frame
};

/// A frame attached to a link (tool centre point, sensor mount).
struct LinkFrame {
  int joint = -1;                ///< the link it is attached to (index of its joint)
  Pose X_LF = Pose::Identity();  ///< the frame in the link frame
};

/// The wrist range sensor: a z-buffer depth image of rows × cols readings over a horizontal
/// and a vertical field of view. The sensor frame S looks along +z, with +x to the right of the
/// image and +y down it (the camera convention).
struct SensorSpec {
  LinkFrame mount;
  int rows = 50;
  int cols = 50;
  double fov_horizontal = 0.8;  ///< [rad], full angle
  double fov_vertical = 0.8;    ///< [rad], full angle
  double min_range = 0.05;      ///< [m]
  double max_range = 1.5;       ///< [m]
  double noise_stddev = 0.0;    ///< [m], Gaussian range noise (0 = off)
};

/// Everything that describes a robot, as read from its JSON file, before validation.
struct RobotDescription {
  std::string id;
  std::string name;
  std::string description;
  std::vector<Joint> joints;
  LinkFrame tool;
  SensorSpec sensor;
  std::vector<double> home;  ///< default start configuration of the planning joints [rad]
  /// Radius [m] of the ball around the base origin assumed free when an exploration starts (the
  /// dissertation's safe region: from the shoulder to the elbow). Scenes may override it.
  double safe_region_radius = 0.3;
  /// Link pairs (by joint index) never checked against each other for self-collision, in
  /// addition to parent–child pairs.
  std::vector<std::pair<int, int>> self_collision_ignore;
};

/// An immutable, validated robot: a tree of revolute joints rooted at a fixed base. Joints
/// marked fixed (the gripper) are held at their fixed position; the remaining `dof()` joints are
/// the planning joints, and every configuration vector `q` in the engine has `dof()` entries in
/// joint order. Share it read-only between threads.
class RobotModel {
 public:
  /// Validates `description` and builds the model.
  /// \throws tauex::Error (invalid_robot) naming the offending field, e.g.
  ///         "joints[2].limits.position", for any inconsistency.
  explicit RobotModel(RobotDescription description);

  const std::string& id() const { return d_.id; }
  const std::string& name() const { return d_.name; }
  const std::string& description() const { return d_.description; }
  const RobotDescription& data() const { return d_; }

  /// All joints, fixed ones included, in declaration order (parents before children).
  const std::vector<Joint>& joints() const { return d_.joints; }
  int numJoints() const { return static_cast<int>(d_.joints.size()); }
  /// Number of planning (non-fixed) joints: the size of every configuration vector.
  int dof() const { return static_cast<int>(planning_.size()); }
  /// Joint index of planning coordinate i.
  int planningJoint(int i) const { return planning_[static_cast<std::size_t>(i)]; }
  /// Planning coordinate of joint j, or -1 if the joint is fixed.
  int planningIndex(int j) const { return planning_index_[static_cast<std::size_t>(j)]; }

  const VecX& lowerLimits() const { return lower_; }    ///< [rad], size dof()
  const VecX& upperLimits() const { return upper_; }    ///< [rad], size dof()
  const VecX& velocityLimits() const { return vmax_; }  ///< [rad/s], size dof()
  const VecX& torqueLimits() const { return taumax_; }  ///< [N·m], size dof()
  const VecX& home() const { return home_; }            ///< [rad], size dof()

  double safeRegionRadius() const { return d_.safe_region_radius; }
  const LinkFrame& tool() const { return d_.tool; }
  const SensorSpec& sensor() const { return d_.sensor; }

  /// Whether links a and b (joint indices) are excluded from self-collision checks: they are
  /// parent and child, or listed in self_collision_ignore.
  bool selfCollisionIgnored(int a, int b) const;

  /// How forward kinematics places joint j's link in its parent's, worked out once: a fixed
  /// joint's link frame (X_PJ turned by fixed_position) is constant, and a joint frame whose
  /// rotation is exactly the identity leaves the joint's rotation as it is.
  struct LinkPlacement {
    bool constant = false;         ///< a fixed joint: the link frame is X_PL
    bool turns_only = false;       ///< X_PJ's rotation is the identity
    Pose X_PL = Pose::Identity();  ///< the link frame of a fixed joint
  };
  const LinkPlacement& placement(int j) const { return placements_[static_cast<std::size_t>(j)]; }

  /// Whether q has dof() finite entries within the joint limits.
  bool withinLimits(const VecX& q) const;

  /// Checks that q has dof() values ("expected N joint values, got M").
  /// \throws tauex::Error (code, invalid_argument by default) at `where`.
  /// Called per configuration on hot paths: a plain comparison, the message only on failure.
  void checkSize(const VecX& q, const char* where = "q",
                 ErrorCode code = ErrorCode::kInvalidArgument) const {
    if (q.size() != dof()) throwSizeError(q, where, code);
  }
  /// Checks a configuration given by a caller: its size, finiteness and limits.
  /// \throws tauex::Error (code) at `where`, naming the joint.
  void checkConfiguration(const VecX& q, const std::string& where,
                          ErrorCode code = ErrorCode::kInvalidArgument) const;

 private:
  [[noreturn]] void throwSizeError(const VecX& q, const char* where, ErrorCode code) const;
  RobotDescription d_;
  std::vector<int> planning_;
  std::vector<int> planning_index_;
  std::vector<LinkPlacement> placements_;
  VecX lower_, upper_, vmax_, taumax_, home_;
};

}  // namespace tauex::robot
