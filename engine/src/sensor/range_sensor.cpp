#include "tauex/sensor/range_sensor.hpp"

#include <limits>

#include "tauex/core/error.hpp"
#include "tauex/core/parallel.hpp"
#include "tauex/robot/kinematics.hpp"

namespace tauex::sensor {

map::MapConfig mapConfigFor(const geometry::Scene& scene, double resolution) {
  map::MapConfig c;
  c.workspace_min = scene.workspace.min;
  c.workspace_max = scene.workspace.max;
  c.resolution = resolution;
  c.safe_center = scene.safe_region.center;
  c.safe_radius = scene.safe_region.radius;
  return c;
}

void occludingCapsules(const std::vector<robot::WorldCapsule>& capsules, const Vec3& p_W,
                       std::vector<robot::WorldCapsule>& out) {
  out.clear();
  for (const auto& c : capsules) {
    if (robot::pointSegmentDistanceSquared(p_W, c.p0, c.p1) > c.radius * c.radius) {
      out.push_back(c);
    }
  }
}

RangeSensor::RangeSensor(std::shared_ptr<const robot::RobotModel> model,
                         std::shared_ptr<const SceneRayCaster> world, const Pose& X_WB)
    : model_(std::move(model)), world_(std::move(world)), X_WB_(X_WB) {
  TAUEX_CHECK(model_ != nullptr, ErrorCode::kInvalidArgument, "model", "is null");
  TAUEX_CHECK(world_ != nullptr, ErrorCode::kInvalidArgument, "world", "is null");
  rays_ = rayPattern(model_->sensor(), model_->sensor().rows, model_->sensor().cols);
}

Pose RangeSensor::sensorPose(const VecX& q) const {
  return X_WB_ * robot::sensorPose(*model_, q);
}

map::Scan RangeSensor::scan(const VecX& q, Rng* noise_rng, int threads) const {
  const robot::SensorSpec& s = spec();
  const Pose X_WS = sensorPose(q);
  std::vector<robot::WorldCapsule> capsules, occluders;
  robot::worldCapsules(*model_, X_WB_, q, capsules);
  occludingCapsules(capsules, X_WS.translation(), occluders);

  map::Scan scan;
  scan.origin = X_WS.translation();
  scan.endpoints.resize(rays_.directions.size());
  scan.outcomes.resize(rays_.directions.size());
  const bool noisy = noise_rng != nullptr && s.noise_stddev > 0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto read = [&](std::size_t i) {
    const Vec3 d_W = X_WS.linear() * rays_.directions[i];  // depth z ↦ origin + z·d_W
    const double len = d_W.norm();
    double z_self = kInf;
    for (const auto& c : occluders) {
      z_self = std::min(z_self, rayCapsuleEntry(scan.origin, d_W, c.p0, c.p1, c.radius));
    }
    const double z_world = world_->castRay(scan.origin, d_W / len, s.max_range * len) / len;
    if (z_self < z_world && z_self < s.max_range) {
      scan.endpoints[i] = scan.origin + z_self * d_W;
      scan.outcomes[i] = map::RayOutcome::kSelfOccluded;
      return;
    }
    if (z_world >= s.max_range) {
      scan.endpoints[i] = scan.origin + s.max_range * d_W;
      scan.outcomes[i] = map::RayOutcome::kMaxRange;
      return;
    }
    double z = z_world;
    if (noisy) z += s.noise_stddev * noise_rng->normal();
    if (z < s.min_range) {
      scan.endpoints[i] = scan.origin + z_world * d_W;
      scan.outcomes[i] = map::RayOutcome::kNoReturn;
    } else if (z >= s.max_range) {
      scan.endpoints[i] = scan.origin + s.max_range * d_W;
      scan.outcomes[i] = map::RayOutcome::kMaxRange;
    } else {
      scan.endpoints[i] = scan.origin + z * d_W;
      scan.outcomes[i] = map::RayOutcome::kHit;
    }
  };
  // Noise is drawn in ray order, so a noisy scan reads its rays in turn.
  parallelFor(rays_.directions.size(), noisy ? 1 : threads, read, 64);
  return scan;
}

}  // namespace tauex::sensor
