#pragma once

#include <vector>

#include "tauex/core/types.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::sensor {

/// A grid of rays over the sensor's field of view. Directions are in the sensor frame S
/// (+z forward, +x right of the image, +y down it) and scaled to z = 1, so the point at depth z
/// (z-buffer depth [m]) along ray i is z·directions[i]. Ray (r, c) passes through the centre of
/// cell (r, c) of a rows × cols split of the image plane, so the rays partition the viewing
/// frustum into equal pyramidal sectors, each of area `pixel_area` on the plane z = 1.
struct RayPattern {
  int rows = 0;
  int cols = 0;
  std::vector<Vec3> directions;  ///< row-major, size rows·cols
  double pixel_area = 0.0;       ///< [m² at z = 1 m]: (2 tan(θ/2)/cols)·(2 tan(φ/2)/rows)
};

/// The rays of a rows × cols image over the field of view of `spec`.
/// \throws tauex::Error (invalid_parameter, "pattern_rows"/"pattern_cols") if rows or cols < 1.
RayPattern rayPattern(const robot::SensorSpec& spec, int rows, int cols);

/// Volume of the viewing frustum between z-buffer depths near and far [m³]:
/// (4/3)·tan(θ/2)·tan(φ/2)·(far³ − near³).
double frustumVolume(const robot::SensorSpec& spec, double near, double far);

/// Parameter t ≥ 0 at which the ray o + t·d (any non-zero d) enters the capsule of segment
/// p0–p1 and radius r [m], or +infinity if it never does. The ray origin must lie outside the
/// capsule.
double rayCapsuleEntry(const Vec3& o, const Vec3& d, const Vec3& p0, const Vec3& p1, double r);

}  // namespace tauex::sensor
