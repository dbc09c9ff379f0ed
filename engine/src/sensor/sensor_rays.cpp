#include "tauex/sensor/sensor_rays.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "tauex/core/error.hpp"

namespace tauex::sensor {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Entry parameter of the unit-direction ray o + s·u into a sphere, or +inf.
double raySphereEntry(const Vec3& o, const Vec3& u, const Vec3& c, double r) {
  const Vec3 oc = o - c;
  const double b = u.dot(oc);
  const double h = b * b - (oc.squaredNorm() - r * r);
  if (h < 0) return kInf;
  const double s = -b - std::sqrt(h);
  return s >= 0 ? s : kInf;
}

}  // namespace

RayPattern rayPattern(const robot::SensorSpec& spec, int rows, int cols) {
  TAUEX_CHECK(rows >= 1 && rows <= 1000, ErrorCode::kInvalidParameter, "pattern_rows",
              "must lie in [1, 1000], got " + std::to_string(rows));
  TAUEX_CHECK(cols >= 1 && cols <= 1000, ErrorCode::kInvalidParameter, "pattern_cols",
              "must lie in [1, 1000], got " + std::to_string(cols));
  RayPattern p;
  p.rows = rows;
  p.cols = cols;
  const double tx = std::tan(0.5 * spec.fov_horizontal);
  const double ty = std::tan(0.5 * spec.fov_vertical);
  p.pixel_area = (2 * tx / cols) * (2 * ty / rows);
  p.directions.reserve(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  for (int r = 0; r < rows; ++r) {
    const double y = ty * (2.0 * (r + 0.5) / rows - 1.0);
    for (int c = 0; c < cols; ++c) {
      const double x = tx * (2.0 * (c + 0.5) / cols - 1.0);
      p.directions.emplace_back(x, y, 1.0);
    }
  }
  return p;
}

double frustumVolume(const robot::SensorSpec& spec, double near, double far) {
  return 4.0 / 3.0 * std::tan(0.5 * spec.fov_horizontal) * std::tan(0.5 * spec.fov_vertical) *
         (far * far * far - near * near * near);
}

double rayCapsuleEntry(const Vec3& o, const Vec3& d, const Vec3& p0, const Vec3& p1, double r) {
  const double len = d.norm();
  const Vec3 u = d / len;
  double best = std::min(raySphereEntry(o, u, p0, r), raySphereEntry(o, u, p1, r));
  // The cylinder body between the end spheres (its flat ends lie inside the spheres).
  const Vec3 ba = p1 - p0;
  const Vec3 oa = o - p0;
  const double baba = ba.squaredNorm();
  const double bard = ba.dot(u);
  const double baoa = ba.dot(oa);
  const double a = baba - bard * bard;
  if (baba > 0 && a > 1e-12 * baba) {
    const double b = baba * u.dot(oa) - baoa * bard;
    const double c = baba * oa.squaredNorm() - baoa * baoa - r * r * baba;
    const double h = b * b - a * c;
    if (h >= 0) {
      const double s = (-b - std::sqrt(h)) / a;
      const double y = baoa + s * bard;
      if (s >= 0 && y > 0 && y < baba) best = std::min(best, s);
    }
  }
  return best / len;
}

}  // namespace tauex::sensor
