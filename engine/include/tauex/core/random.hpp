#pragma once

#include <cstdint>

#include "tauex/core/types.hpp"

namespace tauex {

/// A seeded pseudo-random generator (xoshiro256**) whose streams are the same on every
/// platform and standard library: std:: distributions are not, so the distributions here are
/// written out. Each run, planner or thread owns its own `Rng`; `split()` derives independent
/// child streams deterministically (e.g. one per worker thread).
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1);

  /// Next raw 64-bit value.
  std::uint64_t next();
  /// Uniform in [0, 1).
  double uniform01();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi);
  /// Uniform in the box [lo, hi), one uniform(lo[j], hi[j]) per coordinate j in order.
  VecX uniform(const VecX& lo, const VecX& hi);
  /// Uniform integer in [0, n). Requires n > 0.
  std::uint64_t below(std::uint64_t n);
  /// Standard normal N(0, 1) (Box–Muller, both values used).
  double normal();
  /// A child generator seeded from this one's stream and `stream_id`.
  Rng split(std::uint64_t stream_id);

 private:
  std::uint64_t s_[4];
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace tauex
