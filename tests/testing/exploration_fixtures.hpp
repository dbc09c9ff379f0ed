#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "tauex/core/events.hpp"
#include "tauex/core/types.hpp"
#include "tauex/exploration/algorithms.hpp"
#include "tauex/exploration/explorer.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/event_json.hpp"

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

/// An exploration of `scene` by arm6 with `algorithm` (an exploration algorithm) at its default
/// parameters, seed `seed`, one thread; tests set what they vary on top.
inline session::RunSetup explorationSetup(const io::Catalog& catalog,
                                          std::shared_ptr<const geometry::Scene> scene,
                                          const std::string& algorithm, std::uint64_t seed) {
  session::RunSetup st;
  st.robot = catalog.robot("arm6");
  st.scene = std::move(scene);
  st.request.scene = st.scene->id;
  st.request.algorithm = algorithm;
  st.request.params = ParamSet(
      findAlgorithm(exploration::explorationAlgorithms(), algorithm, "exploration").params);
  st.request.seed = seed;
  st.threads = 1;
  return st;
}

/// Expects the volumes of every scan of a run to add up to the workspace volume [m³] and the
/// explored volume, energy and time never to decrease; returns the last explored volume [m³].
inline double expectMonotoneScans(const RecordingSink& rec, double workspace_volume) {
  double explored = 0, energy = 0, t = 0;
  for (const auto& s : rec.all<ScanApplied>()) {
    EXPECT_NEAR(s.volumes.unknown + s.volumes.free + s.volumes.occupied, workspace_volume, 1e-9);
    EXPECT_GE(s.volumes.explored, explored - 1e-12);
    EXPECT_GE(s.energy, energy - 1e-12);
    EXPECT_GE(s.t, t - 1e-12);
    explored = s.volumes.explored;
    energy = s.energy;
    t = s.t;
  }
  return explored;
}

/// The budget a test sets.
enum class Budget { kEnergy, kTime };

/// Runs `st` with the energy budget (kEnergy) or the time budget [s] (kTime) `limit` and expects
/// it to stop there, within one 1 ms control step; with an energy budget, the last EnergySpent
/// event is at the final energy. Returns the run's events (the last one is Finished).
inline RecordingSink expectBudgetStop(session::RunSetup st, Budget budget, double limit) {
  const bool energy = budget == Budget::kEnergy;
  (energy ? st.request.budget.energy_max : st.request.budget.time_max) = limit;
  RecordingSink rec;
  const Finished fin = exploration::Explorer(st).run(rec);
  EXPECT_EQ(fin.reason, energy ? StopReason::kEnergyBudget : StopReason::kTimeBudget);
  const double reached = energy ? fin.energy : fin.t;
  EXPECT_GE(reached, limit);
  // One control step of arm6 costs |τ|²·h: far below 0.1 for any motion it can make.
  EXPECT_LT(reached - limit, energy ? 0.1 : 0.0011);
  if (energy) {
    const auto spent = rec.all<EnergySpent>();
    EXPECT_FALSE(spent.empty());
    if (!spent.empty()) {
      EXPECT_DOUBLE_EQ(spent.back().energy, fin.energy);
    }
  }
  return rec;
}

/// Runs `st` as it is and again with `threads` threads and expects the same events, in order,
/// to the last bit of their JSON. Returns the events of the first run.
inline RecordingSink expectSameRunWithThreads(const session::RunSetup& st, int threads) {
  session::RunSetup other = st;
  other.threads = threads;
  RecordingSink a, b;
  exploration::Explorer(st).run(a);
  exploration::Explorer(other).run(b);
  EXPECT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < std::min(a.events.size(), b.events.size()); ++i) {
    EXPECT_EQ(io::eventToJson(a.events[i]).dump(), io::eventToJson(b.events[i]).dump()) << i;
  }
  return a;
}

}  // namespace tauex::testing
