#pragma once

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "tauex/core/types.hpp"

namespace tauex::planning {

/// Nearest neighbours among points of a fixed dimension in joint space under the Euclidean
/// metric [rad], with incremental insertion (nanoflann's dynamic k-d forest: a logarithmic set
/// of static trees). Points are identified by their insertion index 0, 1, 2, …. Not thread-safe
/// for concurrent insertion; concurrent queries on an unchanging set are fine.
class NearestNeighbors {
 public:
  /// \throws tauex::Error (invalid_argument) if dimension < 1.
  explicit NearestNeighbors(int dimension);
  ~NearestNeighbors();
  NearestNeighbors(const NearestNeighbors&) = delete;
  NearestNeighbors& operator=(const NearestNeighbors&) = delete;

  int dimension() const { return dim_; }
  std::size_t size() const { return count_; }
  /// The point with index i.
  Eigen::Map<const VecX> point(std::size_t i) const;

  /// Adds p (size dimension()) and returns its index.
  std::size_t add(const VecX& p);
  /// Removes every point.
  void clear();

  /// Index of the point nearest to q; requires size() > 0.
  std::size_t nearest(const VecX& q) const;
  /// The two nearest points to q as in nearestK, by squared distance [rad²] (d2_second: +∞ if
  /// there is one point); requires size() > 0. Returns the nearest one's index.
  std::size_t nearestTwo(const VecX& q, double& d2_first, double& d2_second) const;
  /// The squared distance [rad²] of q to point i, computed as the searches compute it.
  double squaredDistance(const VecX& q, std::size_t i) const;
  /// The k nearest points (fewer if size() < k) as (index, distance [rad]), nearest first.
  void nearestK(const VecX& q, std::size_t k,
                std::vector<std::pair<std::size_t, double>>& out) const;
  /// Every point within distance r [rad] of q as (index, distance [rad]), nearest first.
  void withinRadius(const VecX& q, double r,
                    std::vector<std::pair<std::size_t, double>>& out) const;
  /// The same points as (index, squared distance [rad²]: squaredDistance < r·r), in no order.
  void withinRadiusSquared(const VecX& q, double r,
                           std::vector<std::pair<std::size_t, double>>& out) const;
  /// Turns withinRadiusSquared's output into withinRadius's.
  static void sortByDistance(std::vector<std::pair<std::size_t, double>>& out);

  struct Index;  ///< the nanoflann index (private)

 private:
  int dim_;
  std::size_t count_ = 0;
  std::vector<double> data_;  // count_ × dim_, row-major
  std::unique_ptr<Index> index_;
};

}  // namespace tauex::planning
