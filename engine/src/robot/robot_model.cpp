#include "tauex/robot/robot_model.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace tauex::robot {
namespace {

std::string at(const std::string& base, std::size_t i, const std::string& field) {
  std::ostringstream os;
  os << base << "[" << i << "]" << (field.empty() ? "" : ".") << field;
  return os.str();
}

bool finite(const Vec3& v) {
  return v.allFinite();
}

void checkLinkFrame(const LinkFrame& f, int num_joints, const std::string& where) {
  TAUEX_CHECK(f.joint >= 0 && f.joint < num_joints, ErrorCode::kInvalidRobot, where + ".link",
              "must name a link of the robot");
  TAUEX_CHECK(f.X_LF.matrix().allFinite(), ErrorCode::kInvalidRobot, where, "pose must be finite");
}

}  // namespace

RobotModel::RobotModel(RobotDescription description) : d_(std::move(description)) {
  const auto kBad = ErrorCode::kInvalidRobot;
  TAUEX_CHECK(!d_.id.empty(), kBad, "id", "must not be empty");
  TAUEX_CHECK(!d_.joints.empty(), kBad, "joints", "a robot needs at least one joint");

  std::set<std::string> names;
  std::set<std::string> link_names;
  for (std::size_t i = 0; i < d_.joints.size(); ++i) {
    Joint& j = d_.joints[i];
    const auto check = [&](bool ok, const char* field, const std::string& what) {
      TAUEX_CHECK(ok, kBad, at("joints", i, field), what);
    };
    check(!j.name.empty(), "name", "must not be empty");
    check(names.insert(j.name).second, "name", "duplicate joint name '" + j.name + "'");
    check(!j.link_name.empty(), "link.name", "must not be empty");
    check(link_names.insert(j.link_name).second, "link.name",
          "duplicate link name '" + j.link_name + "'");
    check(j.parent >= -1 && j.parent < static_cast<int>(i), "parent",
          "must name an earlier joint (or the base)");
    check(j.X_PJ.matrix().allFinite(), "origin", "must be finite");
    check(finite(j.axis) && j.axis.norm() > 1e-9, "axis", "must be a finite, non-zero vector");
    j.axis.normalize();
    check(std::isfinite(j.position_min) && std::isfinite(j.position_max), "limits.position",
          "must be finite");
    check(j.position_min <= j.position_max, "limits.position", "min > max");
    check(std::isfinite(j.velocity_max) && j.velocity_max > 0, "limits.velocity",
          "must be positive");
    check(std::isfinite(j.torque_max) && j.torque_max > 0, "limits.torque", "must be positive");
    if (j.fixed) {
      check(std::isfinite(j.fixed_position) && j.fixed_position >= j.position_min &&
                j.fixed_position <= j.position_max,
            "fixed_position", "must lie within the position limits");
    }
    const LinkInertia& m = j.inertia;
    check(std::isfinite(m.mass) && m.mass > 0, "link.mass", "must be positive");
    check(finite(m.com), "link.com", "must be finite");
    check(m.inertia_com.allFinite(), "link.inertia", "must be finite");
    check((m.inertia_com - m.inertia_com.transpose()).norm() <= 1e-12, "link.inertia",
          "must be symmetric");
    const Vec3 ev = Eigen::SelfAdjointEigenSolver<Mat3>(m.inertia_com).eigenvalues();
    check(ev.minCoeff() > 0, "link.inertia", "must be positive definite");
    // The triangle inequality of principal moments: any physical body satisfies it.
    check(ev[0] + ev[1] >= ev[2] * (1 - 1e-9), "link.inertia",
          "principal moments violate the triangle inequality (not a physical body)");
    for (std::size_t c = 0; c < j.collision.size(); ++c) {
      const Capsule& cap = j.collision[c];
      const std::string w = at("joints", i, "link") + at(".collision", c, "");
      TAUEX_CHECK(finite(cap.p0) && finite(cap.p1), kBad, w, "capsule ends must be finite");
      TAUEX_CHECK(std::isfinite(cap.radius) && cap.radius > 0, kBad, w + ".radius",
                  "must be positive");
    }
  }

  checkLinkFrame(d_.tool, numJoints(), "tool");
  checkLinkFrame(d_.sensor.mount, numJoints(), "sensor.mount");
  const SensorSpec& s = d_.sensor;
  TAUEX_CHECK(s.rows > 0 && s.rows <= 1024, kBad, "sensor.rows", "must be in [1, 1024]");
  TAUEX_CHECK(s.cols > 0 && s.cols <= 1024, kBad, "sensor.cols", "must be in [1, 1024]");
  TAUEX_CHECK(s.fov_horizontal > 0 && s.fov_horizontal < M_PI, kBad, "sensor.fov_horizontal",
              "must be in (0, π) rad");
  TAUEX_CHECK(s.fov_vertical > 0 && s.fov_vertical < M_PI, kBad, "sensor.fov_vertical",
              "must be in (0, π) rad");
  TAUEX_CHECK(std::isfinite(s.max_range) && s.max_range > 0, kBad, "sensor.max_range",
              "must be positive");
  TAUEX_CHECK(std::isfinite(s.min_range) && s.min_range >= 0 && s.min_range < s.max_range, kBad,
              "sensor.min_range", "must be in [0, max_range)");
  TAUEX_CHECK(std::isfinite(s.noise_stddev) && s.noise_stddev >= 0, kBad, "sensor.noise_stddev",
              "must be non-negative");

  for (std::size_t k = 0; k < d_.self_collision_ignore.size(); ++k) {
    const auto& [a, b] = d_.self_collision_ignore[k];
    TAUEX_CHECK(a >= 0 && a < numJoints() && b >= 0 && b < numJoints() && a != b, kBad,
                at("self_collision_ignore", k, ""), "must name two different links");
  }

  TAUEX_CHECK(std::isfinite(d_.safe_region_radius) && d_.safe_region_radius > 0, kBad,
              "safe_region_radius", "must be positive");

  planning_index_.assign(d_.joints.size(), -1);
  for (std::size_t i = 0; i < d_.joints.size(); ++i) {
    if (!d_.joints[i].fixed) {
      planning_index_[i] = static_cast<int>(planning_.size());
      planning_.push_back(static_cast<int>(i));
    }
  }
  TAUEX_CHECK(!planning_.empty(), kBad, "joints", "at least one joint must not be fixed");
  const auto n = static_cast<Eigen::Index>(planning_.size());
  lower_.resize(n);
  upper_.resize(n);
  vmax_.resize(n);
  taumax_.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Joint& j = d_.joints[static_cast<std::size_t>(planning_[static_cast<std::size_t>(k)])];
    lower_[k] = j.position_min;
    upper_[k] = j.position_max;
    vmax_[k] = j.velocity_max;
    taumax_[k] = j.torque_max;
  }
  TAUEX_CHECK(static_cast<Eigen::Index>(d_.home.size()) == n, kBad, "home",
              "must have one value per non-fixed joint (" + std::to_string(n) + ")");
  home_ = Eigen::Map<const VecX>(d_.home.data(), n);
  checkConfiguration(home_, "home", kBad);

  for (const Joint& j : d_.joints) {
    LinkPlacement& place = placements_.emplace_back();
    place.constant = j.fixed;
    place.turns_only = j.X_PJ.linear() == Mat3::Identity();
    if (j.fixed) {
      place.X_PL = j.X_PJ;
      place.X_PL.rotate(Eigen::AngleAxisd(j.fixed_position, j.axis));
    }
  }
}

bool RobotModel::selfCollisionIgnored(int a, int b) const {
  if (a == b) return true;
  const auto& ja = d_.joints[static_cast<std::size_t>(a)];
  const auto& jb = d_.joints[static_cast<std::size_t>(b)];
  if (ja.parent == b || jb.parent == a) return true;
  for (const auto& [x, y] : d_.self_collision_ignore) {
    if ((x == a && y == b) || (x == b && y == a)) return true;
  }
  return false;
}

void RobotModel::throwSizeError(const VecX& q, const char* where, ErrorCode code) const {
  throw Error(
      code, where,
      "expected " + std::to_string(dof()) + " joint values, got " + std::to_string(q.size()));
}

bool RobotModel::withinLimits(const VecX& q) const {
  return q.size() == dof() && q.allFinite() && (q.array() >= lower_.array()).all() &&
         (q.array() <= upper_.array()).all();
}

void RobotModel::checkConfiguration(const VecX& q, const std::string& where, ErrorCode code) const {
  checkSize(q, where.c_str(), code);
  for (int k = 0; k < dof(); ++k) {
    const Joint& j = d_.joints[static_cast<std::size_t>(planning_[static_cast<std::size_t>(k)])];
    const std::string w = where + "[" + std::to_string(k) + "]";
    TAUEX_CHECK(std::isfinite(q[k]), code, w, "joint '" + j.name + "' is not finite");
    std::ostringstream os;
    os << "joint '" << j.name << "' = " << q[k] << " rad is outside its limits [" << j.position_min
       << ", " << j.position_max << "]";
    TAUEX_CHECK(q[k] >= j.position_min - 1e-12 && q[k] <= j.position_max + 1e-12, code, w,
                os.str());
  }
}

}  // namespace tauex::robot
