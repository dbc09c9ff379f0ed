#pragma once

#include <memory>
#include <vector>

#include "tauex/core/random.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/map/occupancy_map.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "tauex/robot/robot_model.hpp"
#include "tauex/sensor/scene_ray_caster.hpp"
#include "tauex/sensor/sensor_rays.hpp"

namespace tauex::sensor {

/// The map configuration for exploring a scene: its workspace box and safe region, at
/// `resolution` [m].
map::MapConfig mapConfigFor(const geometry::Scene& scene, double resolution = 0.04);

/// Capsules of the robot that can hide part of the view from sensor origin p_W: every capsule
/// except those that contain p_W (the sensor looks out of the link it is mounted in). Writes
/// into `out`.
void occludingCapsules(const std::vector<robot::WorldCapsule>& capsules, const Vec3& p_W,
                       std::vector<robot::WorldCapsule>& out);

/// The simulated wrist range sensor (z-buffer method): spec.rows × spec.cols readings over the
/// field of view of RobotModel::sensor(), posed at robot::sensorPose(q). Each ray reads the
/// depth of the first scene triangle it meets (SceneRayCaster) unless one of the robot's own
/// link capsules is nearer (self-occlusion). Readings deeper than max_range return nothing
/// (free to max range), shallower than min_range are no return. Optional Gaussian noise on the
/// depth of hits. Immutable; scan() is thread-safe.
class RangeSensor {
 public:
  /// \param X_WB robot base pose in W
  /// \throws tauex::Error (invalid_argument) if a pointer is null.
  RangeSensor(std::shared_ptr<const robot::RobotModel> model,
              std::shared_ptr<const SceneRayCaster> world, const Pose& X_WB);

  /// One scan at planning configuration q [rad] (size dof()). With `noise_rng` and
  /// spec().noise_stddev > 0, each hit's depth gets N(0, σ²) noise drawn in ray order. Without
  /// noise the rays are read on up to `threads` threads (parallelFor), with the same result.
  /// \throws tauex::Error (invalid_argument) if q has the wrong size.
  map::Scan scan(const VecX& q, Rng* noise_rng = nullptr, int threads = 1) const;

  /// Pose of the sensor frame in W at q.
  Pose sensorPose(const VecX& q) const;
  const robot::SensorSpec& spec() const { return model_->sensor(); }
  const RayPattern& rays() const { return rays_; }

 private:
  std::shared_ptr<const robot::RobotModel> model_;
  std::shared_ptr<const SceneRayCaster> world_;
  Pose X_WB_;
  RayPattern rays_;
};

}  // namespace tauex::sensor
