#include "tauex/experiments/explorable_volume.hpp"

#include <cmath>

#include "tauex/core/error.hpp"
#include "tauex/core/random.hpp"
#include "tauex/map/occupancy_map.hpp"
#include "tauex/planning/scene_validity_checker.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "tauex/sensor/scene_ray_caster.hpp"

namespace tauex::experiments {

long long explorableSamples(double value, const std::string& where) {
  TAUEX_CHECK(value >= 1 && value <= 1e6 && value == std::floor(value), ErrorCode::kInvalidArgument,
              where, "must be an integer in [1, 1000000]");
  return static_cast<long long>(value);
}

ExplorableVolume explorableVolume(std::shared_ptr<const geometry::Scene> scene,
                                  std::shared_ptr<const robot::RobotModel> model, double resolution,
                                  long long samples, std::uint64_t seed) {
  TAUEX_CHECK(scene && model, ErrorCode::kInvalidArgument, "explorableVolume",
              "needs a scene and a robot");
  TAUEX_CHECK(samples >= 1, ErrorCode::kInvalidArgument, "samples", "must be at least 1");
  map::OccupancyMap map(sensor::mapConfigFor(*scene, resolution));
  const sensor::RangeSensor sensor(model, std::make_shared<sensor::SceneRayCaster>(*scene),
                                   scene->X_WB);
  const planning::SceneValidityChecker checker(model, scene);
  ExplorableVolume out;
  const VecX start = scene->startOr(model->home());
  if (checker.isValid(start)) {
    map.integrateScan(sensor.scan(start));
    ++out.scans;
  }
  Rng rng(seed);
  while (out.scans < samples && out.draws < 100 * samples) {
    const VecX q = rng.uniform(model->lowerLimits(), model->upperLimits());
    ++out.draws;
    if (!checker.isValid(q)) continue;
    map.integrateScan(sensor.scan(q));
    ++out.scans;
  }
  out.explored_m3 = map.volumes().explored;
  return out;
}

}  // namespace tauex::experiments
