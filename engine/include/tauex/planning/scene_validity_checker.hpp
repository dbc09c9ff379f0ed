#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "tauex/geometry/collision.hpp"
#include "tauex/planning/validity_checker.hpp"

namespace tauex::planning {

/// Validity against a known scene (the ground truth): joint limits, the workspace box,
/// self-collision and the scene's obstacles (geometry::SceneCollision). Motions are checked at
/// resolution() with the far end first, then the interior by bisection, so invalid motions are
/// usually rejected early. Thread-safe; counts the states it checked.
class SceneValidityChecker final : public ValidityChecker {
 public:
  SceneValidityChecker(std::shared_ptr<const robot::RobotModel> model,
                       std::shared_ptr<const geometry::Scene> scene);

  /// Whether q (size dof(), [rad]) is within the joint limits and collision-free.
  bool isValid(const VecX& q) const override;
  /// Whether the straight segment a→b is valid at resolution() (ends included).
  bool isMotionValid(const VecX& a, const VecX& b) const override;

  const geometry::SceneCollision& collision() const { return collision_; }
  const robot::RobotModel& model() const { return collision_.model(); }

  /// Number of states checked by isValid and isMotionValid since construction or the last reset.
  std::uint64_t stateChecks() const { return checks_.load(std::memory_order_relaxed); }

 private:
  geometry::SceneCollision collision_;
  mutable std::atomic<std::uint64_t> checks_{0};
};

}  // namespace tauex::planning
