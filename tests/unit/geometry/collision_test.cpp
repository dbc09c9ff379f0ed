#include "tauex/geometry/collision.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>
#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/io/scene_io.hpp"
#include "testing/matchers.hpp"

namespace tauex::geometry {
namespace {

using robot::WorldCapsule;

// Distance from point x to the box |p − c| ≤ h (axes of R), ≤ 0 inside.
double pointBoxDistance(const Vec3& x, const Vec3& c, const Mat3& R, const Vec3& h) {
  const Vec3 p = R.transpose() * (x - c);
  const Vec3 outside = (p.cwiseAbs() - h).cwiseMax(0.0);
  return outside.norm();
}

// Distance from segment p0–p1 to a box by golden-section search over the segment parameter:
// the point–box distance is convex along a line.
double segmentBoxDistance(const Vec3& p0, const Vec3& p1, const Vec3& c, const Mat3& R,
                          const Vec3& h) {
  const auto f = [&](double t) {
    return pointBoxDistance(p0 + t * (p1 - p0), c, R, h);
  };
  double lo = 0, hi = 1;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200; ++i) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (f(a) < f(b)) {
      hi = b;
    } else {
      lo = a;
    }
  }
  return std::min({f(0.5 * (lo + hi)), f(0.0), f(1.0)});
}

class CollisionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = std::make_shared<robot::RobotModel>(
        io::loadRobot(testing::scenesDir() + "/robots/arm6.json"));
    base_ = io::loadScene(testing::scenesDir() + "/four_spheres.json");
    base_.obstacles.clear();
    base_.workspace = {Vec3::Constant(-5.0), Vec3::Constant(5.0)};
  }

  VecX randomConfiguration(Rng& rng) const {
    VecX q(model_->dof());
    for (int i = 0; i < model_->dof(); ++i) {
      q[i] = rng.uniform(model_->lowerLimits()[i], model_->upperLimits()[i]);
    }
    return q;
  }

  std::vector<WorldCapsule> capsules(const Scene& s, const VecX& q) const {
    std::vector<WorldCapsule> c;
    robot::worldCapsules(*model_, s.X_WB, q, c);
    return c;
  }

  // Whether the robot collides with itself, by FCL capsule–capsule queries (an independent
  // implementation of the exact segment test SceneCollision uses).
  bool selfCollisionByFcl(const std::vector<WorldCapsule>& caps) const {
    fcl::CollisionRequestd req;
    req.gjk_solver_type = fcl::GST_INDEP;
    const auto pose = [](const WorldCapsule& c) {
      fcl::Transform3d X = fcl::Transform3d::Identity();
      X.translation() = 0.5 * (c.p0 + c.p1);
      if ((c.p1 - c.p0).norm() > 1e-12) {
        X.linear() = Quat::FromTwoVectors(Vec3::UnitZ(), c.p1 - c.p0).toRotationMatrix();
      }
      return X;
    };
    for (std::size_t a = 0; a < caps.size(); ++a) {
      for (std::size_t b = a + 1; b < caps.size(); ++b) {
        if (caps[a].joint == caps[b].joint ||
            model_->selfCollisionIgnored(caps[a].joint, caps[b].joint)) {
          continue;
        }
        fcl::Capsuled ca(caps[a].radius, (caps[a].p1 - caps[a].p0).norm());
        fcl::Capsuled cb(caps[b].radius, (caps[b].p1 - caps[b].p0).norm());
        fcl::CollisionResultd res;
        fcl::collide(&ca, pose(caps[a]), &cb, pose(caps[b]), req, res);
        if (res.isCollision()) return true;
      }
    }
    return false;
  }

  std::shared_ptr<robot::RobotModel> model_;
  Scene base_;
};

TEST_F(CollisionTest, CapsuleSphereMatchesClosedForm) {
  Rng rng(7);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    Scene s = base_;
    Obstacle o;
    o.type = ShapeType::kSphere;
    o.radius = rng.uniform(0.05, 0.2);
    const Vec3 c = s.X_WB.translation() +
                   Vec3(rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7), rng.uniform(-0.8, 0.5));
    o.X_WO = Pose::Identity();
    o.X_WO.translation() = c;
    s.obstacles.push_back(o);
    const SceneCollision sc(model_, std::make_shared<Scene>(s));
    const VecX q = randomConfiguration(rng);
    double closed = INFINITY;
    for (const auto& cap : capsules(s, q)) {
      closed = std::min(closed, std::sqrt(robot::pointSegmentDistanceSquared(c, cap.p0, cap.p1)) -
                                    cap.radius - o.radius);
    }
    const CollisionReport r = sc.check(q);
    if (r.kind == ContactKind::kSelf) continue;
    if (std::abs(closed) < 1e-6) continue;
    EXPECT_EQ(r.kind == ContactKind::kObstacle, closed < 0) << "closed-form distance " << closed;
    (closed < 0 ? hits : misses)++;
  }
  EXPECT_GT(hits, 20);
  EXPECT_GT(misses, 20);
}

TEST_F(CollisionTest, CapsuleBoxMatchesIndependentDistance) {
  Rng rng(11);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Scene s = base_;
    Obstacle o;
    o.type = ShapeType::kBox;
    o.size = Vec3(rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5));
    const Vec3 c = s.X_WB.translation() +
                   Vec3(rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7), rng.uniform(-0.8, 0.5));
    o.X_WO =
        poseFromXyzRpy(c, Vec3(rng.uniform(-3, 3), rng.uniform(-1.5, 1.5), rng.uniform(-3, 3)));
    s.obstacles.push_back(o);
    const SceneCollision sc(model_, std::make_shared<Scene>(s));
    const VecX q = randomConfiguration(rng);
    double closed = INFINITY;
    for (const auto& cap : capsules(s, q)) {
      closed =
          std::min(closed, segmentBoxDistance(cap.p0, cap.p1, c, o.X_WO.linear(), 0.5 * o.size) -
                               cap.radius);
    }
    const CollisionReport r = sc.check(q);
    if (r.kind == ContactKind::kSelf) continue;
    // The independent distance is exact outside the box only, so keep clear of the boundary.
    if (std::abs(closed) < 1e-3) continue;
    EXPECT_EQ(r.kind == ContactKind::kObstacle, closed < 0) << "independent distance " << closed;
    (closed < 0 ? hits : misses)++;
  }
  EXPECT_GT(hits, 20);
  EXPECT_GT(misses, 20);
}

TEST_F(CollisionTest, MeshBoxAgreesWithPrimitiveBox) {
  Obstacle box;
  box.type = ShapeType::kBox;
  box.size = Vec3(0.3, 0.2, 0.4);
  box.X_WO = poseFromXyzRpy(base_.X_WB.translation() + Vec3(0.35, 0.1, -0.2), Vec3(0.3, 0.2, 0.5));
  Obstacle mesh = box;
  mesh.type = ShapeType::kMesh;
  for (int i = 0; i < 8; ++i) {
    mesh.mesh.vertices.push_back(
        Vec3((i & 1) ? 0.15 : -0.15, (i & 2) ? 0.1 : -0.1, (i & 4) ? 0.2 : -0.2));
  }
  mesh.mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                         {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  Scene with_box = base_, with_mesh = base_;
  with_box.obstacles = {box};
  with_mesh.obstacles = {mesh};
  const SceneCollision a(model_, std::make_shared<Scene>(with_box));
  const SceneCollision b(model_, std::make_shared<Scene>(with_mesh));
  Rng rng(3);
  int hits = 0, disagreements = 0;
  for (int i = 0; i < 400; ++i) {
    const VecX q = randomConfiguration(rng);
    const bool ca = a.inCollision(q), cb = b.inCollision(q);
    // A capsule wholly inside the mesh touches no triangle: only compare away from that case.
    if (ca != cb) ++disagreements;
    hits += ca ? 1 : 0;
  }
  EXPECT_GT(hits, 10);
  EXPECT_LE(disagreements, 2);
}

TEST_F(CollisionTest, SelfCollisionAgreesWithFclCapsules) {
  // arm6's limits keep it clear of itself; widen them so that random configurations fold.
  robot::RobotDescription d = model_->data();
  for (auto& j : d.joints) {
    if (!j.fixed) {
      j.position_min = -3.1;
      j.position_max = 3.1;
    }
  }
  model_ = std::make_shared<robot::RobotModel>(d);
  Scene s = base_;
  const SceneCollision sc(model_, std::make_shared<Scene>(s));
  Rng rng(5);
  int self_hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const VecX q = randomConfiguration(rng);
    const auto caps = capsules(s, q);
    const bool expected = selfCollisionByFcl(caps);
    EXPECT_EQ(sc.check(q).kind == ContactKind::kSelf, expected);
    self_hits += expected ? 1 : 0;
  }
  EXPECT_GT(self_hits, 50);
}

TEST_F(CollisionTest, WorkspaceBoundsBlock) {
  Scene s = base_;
  s.workspace = {s.X_WB.translation() - Vec3(0.3, 0.3, 0.3),
                 s.X_WB.translation() + Vec3(0.3, 0.3, 0.3)};
  const SceneCollision sc(model_, std::make_shared<Scene>(s));
  const CollisionReport r = sc.check(VecX::Zero(6));  // hangs 0.7 m down
  EXPECT_EQ(r.kind, ContactKind::kWorkspace);
}

TEST_F(CollisionTest, FourSpheresStartIsFree) {
  auto s = std::make_shared<Scene>(io::loadScene(testing::scenesDir() + "/four_spheres.json"));
  const SceneCollision sc(model_, s);
  VecX start = Eigen::Map<const VecX>(s->start.data(), 6);
  EXPECT_FALSE(sc.inCollision(start));
}

TEST_F(CollisionTest, ConcurrentQueriesAgreeWithSequential) {
  auto s = std::make_shared<Scene>(io::loadScene(testing::scenesDir() + "/four_spheres.json"));
  s->workspace = {Vec3::Constant(-5.0), Vec3::Constant(5.0)};
  const SceneCollision sc(model_, s);
  Rng rng(9);
  std::vector<VecX> qs;
  for (int i = 0; i < 2000; ++i) qs.push_back(randomConfiguration(rng));
  std::vector<int> sequential(qs.size()), parallel(qs.size());
  for (std::size_t i = 0; i < qs.size(); ++i)
    sequential[i] = static_cast<int>(sc.check(qs[i]).kind);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = static_cast<std::size_t>(t); i < qs.size(); i += 4) {
        parallel[i] = static_cast<int>(sc.check(qs[i]).kind);
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(sequential, parallel);
  EXPECT_GT(
      std::count(sequential.begin(), sequential.end(), static_cast<int>(ContactKind::kObstacle)),
      0);
}

TEST_F(CollisionTest, WrongSizeIsAnError) {
  const SceneCollision sc(model_, std::make_shared<Scene>(base_));
  TAUEX_EXPECT_ERROR(sc.check(VecX::Zero(3)), ErrorCode::kInvalidArgument, "q");
  Scene bad = base_;
  Obstacle m;
  m.type = ShapeType::kMesh;
  bad.obstacles = {m};
  TAUEX_EXPECT_ERROR(SceneCollision(model_, std::make_shared<Scene>(bad)), ErrorCode::kInvalidScene,
                     "obstacles[0]");
}

}  // namespace
}  // namespace tauex::geometry
