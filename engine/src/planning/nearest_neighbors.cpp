#include "tauex/planning/nearest_neighbors.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>

#include <nanoflann.hpp>

#include "tauex/core/error.hpp"

namespace tauex::planning {

namespace {

// The dataset view nanoflann reads points through (by index, so growing the storage is safe).
struct Dataset {
  const std::vector<double>* data;
  const std::size_t* count;
  int dim;
  std::size_t kdtree_get_point_count() const { return *count; }
  double kdtree_get_pt(std::size_t i, std::size_t d) const {
    return (*data)[i * static_cast<std::size_t>(dim) + d];
  }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox& /*bb*/) const {
    return false;
  }
};

using Metric = nanoflann::L2_Simple_Adaptor<double, Dataset>;
using Tree = nanoflann::KDTreeSingleIndexDynamicAdaptor<Metric, Dataset, -1, std::uint32_t>;

}  // namespace

struct NearestNeighbors::Index {
  Dataset dataset;
  Tree tree;
  Index(const std::vector<double>* data, const std::size_t* count, int dim)
      : dataset{data, count, dim},
        tree(dim, dataset, nanoflann::KDTreeSingleIndexAdaptorParams(12)) {}
};

NearestNeighbors::NearestNeighbors(int dimension) : dim_(dimension) {
  TAUEX_CHECK(dimension >= 1, ErrorCode::kInvalidArgument, "dimension",
              "nearest neighbours need a dimension of at least 1");
  index_ = std::make_unique<Index>(&data_, &count_, dim_);
}

NearestNeighbors::~NearestNeighbors() = default;

Eigen::Map<const VecX> NearestNeighbors::point(std::size_t i) const {
  assert(i < count_);
  return Eigen::Map<const VecX>(data_.data() + i * static_cast<std::size_t>(dim_), dim_);
}

std::size_t NearestNeighbors::add(const VecX& p) {
  TAUEX_CHECK(p.size() == dim_, ErrorCode::kInvalidArgument, "point",
              "expected " + std::to_string(dim_) + " coordinates");
  data_.insert(data_.end(), p.data(), p.data() + dim_);
  const std::size_t i = count_++;
  index_->tree.addPoints(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i));
  return i;
}

void NearestNeighbors::clear() {
  data_.clear();
  count_ = 0;
  index_ = std::make_unique<Index>(&data_, &count_, dim_);
}

std::size_t NearestNeighbors::nearest(const VecX& q) const {
  assert(count_ > 0 && q.size() == dim_);
  std::size_t index = 0;
  double d2 = 0;
  nanoflann::KNNResultSet<double, std::size_t> result(1);
  result.init(&index, &d2);
  index_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  return index;
}

std::size_t NearestNeighbors::nearestTwo(const VecX& q, double& d2_first, double& d2_second) const {
  assert(count_ > 0 && q.size() == dim_);
  std::size_t index[2] = {0, 0};
  double d2[2] = {0.0, std::numeric_limits<double>::infinity()};
  nanoflann::KNNResultSet<double, std::size_t> result(2);
  result.init(index, d2);
  index_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  d2_first = d2[0];
  d2_second = result.size() > 1 ? d2[1] : std::numeric_limits<double>::infinity();
  return index[0];
}

double NearestNeighbors::squaredDistance(const VecX& q, std::size_t i) const {
  assert(i < count_ && q.size() == dim_);
  return Metric(index_->dataset).evalMetric(q.data(), i, static_cast<std::size_t>(dim_));
}

void NearestNeighbors::nearestK(const VecX& q, std::size_t k,
                                std::vector<std::pair<std::size_t, double>>& out) const {
  assert(q.size() == dim_);
  out.clear();
  if (k == 0 || count_ == 0) return;
  k = std::min(k, count_);
  std::vector<std::size_t> indices(k);
  std::vector<double> d2(k);
  nanoflann::KNNResultSet<double, std::size_t> result(k);
  result.init(indices.data(), d2.data());
  index_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  for (std::size_t i = 0; i < result.size(); ++i) out.emplace_back(indices[i], std::sqrt(d2[i]));
  // The forest merges per-tree results in order, so the KNN set is sorted already.
}

void NearestNeighbors::withinRadius(const VecX& q, double r,
                                    std::vector<std::pair<std::size_t, double>>& out) const {
  withinRadiusSquared(q, r, out);
  sortByDistance(out);
}

void NearestNeighbors::withinRadiusSquared(const VecX& q, double r,
                                           std::vector<std::pair<std::size_t, double>>& out) const {
  assert(q.size() == dim_);
  out.clear();
  if (count_ == 0 || !(r >= 0)) return;
  nanoflann::RadiusResultSet<double, std::size_t> result(r * r, out);
  index_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
}

void NearestNeighbors::sortByDistance(std::vector<std::pair<std::size_t, double>>& out) {
  for (auto& e : out) e.second = std::sqrt(e.second);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.second < b.second || (a.second == b.second && a.first < b.first);
  });
}

}  // namespace tauex::planning
