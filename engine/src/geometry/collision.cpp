#include "tauex/geometry/collision.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include "tauex/core/error.hpp"

namespace tauex::geometry {

namespace {

using FclGeometry = fcl::CollisionGeometryd;

struct FclObstacle {
  std::shared_ptr<FclGeometry> geometry;
  fcl::Transform3d X_WO;
  Aabb bounds;  // world frame
};

std::shared_ptr<FclGeometry> makeGeometry(const Obstacle& o, const std::string& where) {
  switch (o.type) {
    case ShapeType::kBox: return std::make_shared<fcl::Boxd>(o.size);
    case ShapeType::kSphere: return std::make_shared<fcl::Sphered>(o.radius);
    case ShapeType::kCylinder: return std::make_shared<fcl::Cylinderd>(o.radius, o.length);
    case ShapeType::kCapsule: return std::make_shared<fcl::Capsuled>(o.radius, o.length);
    case ShapeType::kMesh: {
      TAUEX_CHECK(!o.mesh.triangles.empty(), ErrorCode::kInvalidScene, where,
                  "mesh '" + o.mesh_file + "' has no triangles");
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Triangle> triangles;
      triangles.reserve(o.mesh.triangles.size());
      for (const auto& t : o.mesh.triangles) {
        triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                               static_cast<std::size_t>(t[2]));
      }
      model->beginModel();
      model->addSubModel(o.mesh.vertices, triangles);
      model->endModel();
      model->computeLocalAABB();
      return model;
    }
  }
  throw Error(ErrorCode::kInvalidScene, where, "unsupported obstacle type");
}

// The FCL pose of a capsule (centred, axis along its local z) spanning p0–p1 in W.
fcl::Transform3d capsulePose(const Vec3& p0, const Vec3& p1) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = 0.5 * (p0 + p1);
  const Vec3 d = p1 - p0;
  if (d.squaredNorm() > 1e-24) {
    X.linear() = Quat::FromTwoVectors(Vec3::UnitZ(), d).toRotationMatrix();
  }
  return X;
}

bool boxesOverlap(const Aabb& a, const Vec3& lo, const Vec3& hi) {
  return (a.min.array() <= hi.array()).all() && (lo.array() <= a.max.array()).all();
}

}  // namespace

struct SceneCollision::Impl {
  std::vector<FclObstacle> obstacles;
  std::vector<std::pair<int, int>> self_pairs;  // capsule indices in worldCapsules order
  std::vector<int> capsule_joint;
  fcl::CollisionRequestd request;
};

SceneCollision::SceneCollision(std::shared_ptr<const robot::RobotModel> model,
                               std::shared_ptr<const Scene> scene)
    : model_(std::move(model)), scene_(std::move(scene)), impl_(std::make_unique<Impl>()) {
  TAUEX_CHECK(model_ != nullptr, ErrorCode::kInvalidArgument, "model", "no robot model");
  TAUEX_CHECK(scene_ != nullptr, ErrorCode::kInvalidArgument, "scene", "no scene");
  for (std::size_t i = 0; i < scene_->obstacles.size(); ++i) {
    const Obstacle& o = scene_->obstacles[i];
    const std::string where = "obstacles[" + std::to_string(i) + "]";
    fcl::Transform3d X = fcl::Transform3d::Identity();
    X.linear() = o.X_WO.linear();
    X.translation() = o.X_WO.translation();
    impl_->obstacles.push_back({makeGeometry(o, where), X, o.bounds()});
  }
  for (int j = 0; j < model_->numJoints(); ++j) {
    for (std::size_t c = 0; c < model_->joints()[static_cast<std::size_t>(j)].collision.size();
         ++c) {
      impl_->capsule_joint.push_back(j);
    }
  }
  const int n = static_cast<int>(impl_->capsule_joint.size());
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const int ja = impl_->capsule_joint[static_cast<std::size_t>(a)];
      const int jb = impl_->capsule_joint[static_cast<std::size_t>(b)];
      if (ja != jb && !model_->selfCollisionIgnored(ja, jb)) impl_->self_pairs.emplace_back(a, b);
    }
  }
  impl_->request.num_max_contacts = 1;
  impl_->request.enable_contact = false;
  impl_->request.gjk_solver_type = fcl::GST_INDEP;
}

SceneCollision::~SceneCollision() = default;

CollisionReport SceneCollision::check(const VecX& q) const {
  model_->checkSize(q);
  thread_local std::vector<robot::WorldCapsule> capsules;
  robot::worldCapsules(*model_, scene_->X_WB, q, capsules);
  return check(capsules);
}

CollisionReport SceneCollision::check(const std::vector<robot::WorldCapsule>& capsules) const {
  const Aabb& ws = scene_->workspace;
  for (const auto& c : capsules) {
    const Vec3 r = Vec3::Constant(c.radius);
    const Vec3 lo = c.p0.cwiseMin(c.p1) - r;
    const Vec3 hi = c.p0.cwiseMax(c.p1) + r;
    if ((lo.array() < ws.min.array()).any() || (hi.array() > ws.max.array()).any()) {
      return {ContactKind::kWorkspace, c.joint, -1};
    }
  }
  for (const auto& [a, b] : impl_->self_pairs) {
    const auto& ca = capsules[static_cast<std::size_t>(a)];
    const auto& cb = capsules[static_cast<std::size_t>(b)];
    const double rr = ca.radius + cb.radius;
    if (robot::segmentSegmentDistanceSquared(ca.p0, ca.p1, cb.p0, cb.p1) < rr * rr) {
      return {ContactKind::kSelf, ca.joint, cb.joint};
    }
  }
  for (const auto& c : capsules) {
    const Vec3 r = Vec3::Constant(c.radius);
    const Vec3 lo = c.p0.cwiseMin(c.p1) - r;
    const Vec3 hi = c.p0.cwiseMax(c.p1) + r;
    bool posed = false;
    fcl::Capsuled shape(c.radius, (c.p1 - c.p0).norm());
    fcl::Transform3d X_WC;
    for (std::size_t i = 0; i < impl_->obstacles.size(); ++i) {
      const FclObstacle& o = impl_->obstacles[i];
      if (!boxesOverlap(o.bounds, lo, hi)) continue;
      if (!posed) {
        shape.computeLocalAABB();
        X_WC = capsulePose(c.p0, c.p1);
        posed = true;
      }
      fcl::CollisionResultd result;
      fcl::collide(&shape, X_WC, o.geometry.get(), o.X_WO, impl_->request, result);
      if (result.isCollision()) return {ContactKind::kObstacle, c.joint, static_cast<int>(i)};
    }
  }
  return {};
}

}  // namespace tauex::geometry
