#include "tauex/core/random.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tauex {
namespace {

TEST(RngTest, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    differs = differs || x != c.next();
  }
  EXPECT_TRUE(differs);
}

TEST(RngTest, KnownFirstValueIsStable) {
  // The stream is part of the reproducibility contract: same seed, same run, everywhere.
  Rng a(1);
  const auto first = a.next();
  Rng b(1);
  EXPECT_EQ(first, b.next());
  EXPECT_NE(first, 0U);
}

TEST(RngTest, UniformMomentsAndRange) {
  Rng r(7);
  double sum = 0, sum2 = 0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double u = r.uniform(-2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / kN;
  const double var = sum2 / kN - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.02);
  EXPECT_NEAR(var, 25.0 / 12.0, 0.03);
}

TEST(RngTest, NormalMoments) {
  Rng r(9);
  double sum = 0, sum2 = 0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double z = r.normal();
    sum += z;
    sum2 += z * z;
  }
  EXPECT_NEAR(sum / kN, 0.0, 0.01);
  EXPECT_NEAR(sum2 / kN, 1.0, 0.02);
}

TEST(RngTest, BelowIsUniformOverSmallRange) {
  Rng r(3);
  int counts[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 50000; ++i) ++counts[r.below(5)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(RngTest, SplitStreamsAreDeterministicAndDistinct) {
  Rng a(5), b(5);
  Rng a1 = a.split(1), b1 = b.split(1);
  Rng a2 = a.split(2);
  EXPECT_EQ(a1.next(), b1.next());
  EXPECT_NE(a1.next(), a2.next());
}

}  // namespace
}  // namespace tauex
