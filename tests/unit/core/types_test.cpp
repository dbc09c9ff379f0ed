#include "tauex/core/types.hpp"

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "testing/matchers.hpp"

namespace tauex {
namespace {

TEST(TypesTest, RpyRoundTrip) {
  Rng rng(11);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 rpy(rng.uniform(-3.1, 3.1), rng.uniform(-1.5, 1.5), rng.uniform(-3.1, 3.1));
    EXPECT_TRUE(testing::matricesNear(rpyFromRotation(rotationFromRpy(rpy)), rpy, 1e-9));
  }
}

TEST(TypesTest, RpyIsZyxOrder) {
  const Mat3 r = rotationFromRpy(Vec3(0, 0, M_PI / 2));
  EXPECT_TRUE(testing::matricesNear(r * Vec3::UnitX(), Vec3::UnitY(), 1e-12));
  const Mat3 r2 = rotationFromRpy(Vec3(M_PI / 2, 0, 0));
  EXPECT_TRUE(testing::matricesNear(r2 * Vec3::UnitY(), Vec3::UnitZ(), 1e-12));
}

}  // namespace
}  // namespace tauex
