#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tauex/core/types.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::geometry {

/// What a collision query found first, in the order the checks run: the workspace bounds,
/// self-collision, then the scene's obstacles.
enum class ContactKind { kNone, kWorkspace, kSelf, kObstacle };

/// The outcome of one collision query at a configuration.
struct CollisionReport {
  ContactKind kind = ContactKind::kNone;
  int link = -1;   ///< joint index of the robot link involved (-1 if none)
  int other = -1;  ///< the other link (kSelf) or the obstacle index (kObstacle), else -1
  bool collision() const { return kind != ContactKind::kNone; }
};

/// Collision checking of one robot against one static scene: the robot's link capsules
/// (robot::worldCapsules, base at Scene::X_WB) against the scene's primitives and meshes
/// through FCL (meshes as BVHModel<OBBRSS>, GJK solver GST_INDEP), self-collision between
/// every pair of links the model does not ignore (exact capsule–capsule test), and the
/// workspace box (every capsule must lie inside it). The FCL geometry is built once and shared
/// read-only; each query poses its capsules on the caller's stack, so every method is
/// thread-safe and the object is immutable after construction.
class SceneCollision {
 public:
  /// \throws tauex::Error (invalid_scene) if an obstacle cannot be turned into FCL geometry
  ///         (e.g. a mesh without triangles), naming "obstacles[i]".
  SceneCollision(std::shared_ptr<const robot::RobotModel> model,
                 std::shared_ptr<const Scene> scene);
  ~SceneCollision();
  SceneCollision(const SceneCollision&) = delete;
  SceneCollision& operator=(const SceneCollision&) = delete;

  /// Whether the robot at planning configuration q (size dof(), [rad]) leaves the workspace,
  /// collides with itself or touches an obstacle. Joint limits are not checked here.
  /// \throws tauex::Error (invalid_argument) if q has the wrong size.
  bool inCollision(const VecX& q) const { return check(q).collision(); }

  /// Same, telling which check failed first and between what.
  CollisionReport check(const VecX& q) const;

  /// The same checks on capsules already posed in W (as robot::worldCapsules gives them).
  CollisionReport check(const std::vector<robot::WorldCapsule>& capsules) const;

  const robot::RobotModel& model() const { return *model_; }
  const Scene& scene() const { return *scene_; }

 private:
  struct Impl;
  std::shared_ptr<const robot::RobotModel> model_;
  std::shared_ptr<const Scene> scene_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tauex::geometry
