// The engine's forward kinematics of every built-in robot, written to (and checked against)
// tests/data/kinematics/poses.json, which web/test/kinematics.test.js holds the browser client's
// kinematics.js to. TAUEX_UPDATE_FIXTURES=1 rewrites the file from the engine.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/robot/arm_pose.hpp"
#include "tauex/robot/kinematics.hpp"
#include "testing/matchers.hpp"

namespace tauex::robot {
namespace {

const std::string kFixture = std::string(TAUEX_TEST_DATA_DIR) + "/kinematics/poses.json";

// A 4×4 row-major homogeneous transform, as kinematics.js stores poses.
nlohmann::json rowMajor(const Pose& X) {
  const Eigen::Matrix4d m = X.matrix();
  nlohmann::json out = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out.push_back(m(r, c));
  }
  return out;
}

nlohmann::json point(const Vec3& p) {
  return {p.x(), p.y(), p.z()};
}

// Every built-in robot as GET /robots/{id} sends it, and its sensor, tool and capsules (base at
// the identity) at q = 0, its home and three configurations drawn uniformly in its limits.
nlohmann::json enginePoses() {
  const io::Catalog catalog = io::Catalog::load(io::Catalog::defaultDir());
  nlohmann::json robots = nlohmann::json::object();
  for (const auto& model : catalog.robots()) {
    std::vector<VecX> qs = {VecX::Zero(model->dof()), model->home()};
    Rng rng(11);
    for (int k = 0; k < 3; ++k) {
      VecX q(model->dof());
      for (int j = 0; j < model->dof(); ++j) {
        q[j] = rng.uniform(model->lowerLimits()[j], model->upperLimits()[j]);
      }
      qs.push_back(q);
    }
    nlohmann::json configurations = nlohmann::json::array();
    ArmPose pose;
    for (const VecX& q : qs) {
      poseArm(*model, Pose::Identity(), q, pose);
      nlohmann::json capsules = nlohmann::json::array();
      for (const auto& c : pose.capsules) {
        capsules.push_back({{"from", point(c.p0)}, {"to", point(c.p1)}, {"radius", c.radius}});
      }
      configurations.push_back({{"q", std::vector<double>(q.data(), q.data() + q.size())},
                                {"sensor", rowMajor(pose.X_WS)},
                                {"tool", rowMajor(toolPose(*model, q))},
                                {"capsules", capsules}});
    }
    robots[model->id()] = {{"robot", io::robotToJson(*model)}, {"configurations", configurations}};
  }
  return robots;
}

// Numbers equal within `tol` (relative to 1), the rest of the JSON exactly.
void expectNear(const nlohmann::json& a, const nlohmann::json& b, const std::string& where,
                double tol) {
  if (a.is_number() && b.is_number()) {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), tol) << where;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << where;
  if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (std::size_t i = 0; i < a.size(); ++i) {
      expectNear(a[i], b[i], where + "[" + std::to_string(i) + "]", tol);
    }
  } else if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (const auto& [key, value] : a.items()) {
      ASSERT_TRUE(b.contains(key)) << where << "." << key;
      expectNear(value, b.at(key), where + "." + key, tol);
    }
  } else {
    EXPECT_EQ(a, b) << where;
  }
}

TEST(KinematicsFixture, TheCommittedPosesAreTheEngines) {
  const nlohmann::json now = enginePoses();
  const char* update = std::getenv("TAUEX_UPDATE_FIXTURES");
  if (update != nullptr && std::string(update) == "1") {
    io::writeTextFile(kFixture, now.dump(1) + "\n");
  }
  const nlohmann::json stored = io::readJsonFile(kFixture);
  ASSERT_GE(stored.size(), 3u) << "arm6, ur5e and panda at least";
  expectNear(now, stored, "poses", 1e-12);
}

}  // namespace
}  // namespace tauex::robot
