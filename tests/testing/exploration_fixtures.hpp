#pragma once

#include <memory>
#include <variant>
#include <vector>

#include "tauex/core/events.hpp"
#include "tauex/core/types.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/io/catalog.hpp"

namespace tauex::testing {

/// An EventSink that keeps every event of a run, in order.
struct RecordingSink final : EventSink {
  std::vector<Event> events;
  void onEvent(const Event& e) override { events.push_back(e); }
  /// The events of type T, in order.
  template <typename T>
  std::vector<T> all() const {
    std::vector<T> out;
    for (const auto& e : events) {
      if (const auto* x = std::get_if<T>(&e)) out.push_back(*x);
    }
    return out;
  }
};

/// A small room in front of arm6: E1's robot, base and start with the workspace cut down to
/// 1.5 × 1.0 × 0.8 m and a 0.2 m crate as the only obstacle, so an exploration run finishes in
/// a few iterations.
inline geometry::Scene tinyRoomScene(const io::Catalog& catalog) {
  geometry::Scene s = *catalog.scene("E1").scene;
  s.id = "tiny";
  s.workspace = {Vec3(-0.3, -0.5, 0.8), Vec3(1.2, 0.5, 1.6)};
  geometry::Obstacle crate;
  crate.type = geometry::ShapeType::kBox;
  crate.size = Vec3(0.2, 0.2, 0.2);
  crate.X_WO = poseFromXyzRpy(Vec3(0.8, 0.15, 1.1), Vec3::Zero());
  s.obstacles = {crate};
  return s;
}

}  // namespace tauex::testing
