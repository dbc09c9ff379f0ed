#include "tauex/io/json_util.hpp"

namespace tauex::io {

nlohmann::json toJson(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json toJson(const VecX& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

nlohmann::json toJson(const Pose& X) {
  return {{"xyz", toJson(Vec3(X.translation()))}, {"rpy", toJson(rpyFromRotation(X.linear()))}};
}

}  // namespace tauex::io
