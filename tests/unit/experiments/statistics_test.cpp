#include "tauex/experiments/statistics.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "testing/matchers.hpp"

namespace tauex::experiments {
namespace {

TEST(AverageRanks, TiesShareTheAverageRank) {
  const std::vector<double> r = averageRanks({20, 10, 30, 20});
  EXPECT_EQ(r, (std::vector<double>{2.5, 1, 4, 2.5}));
  EXPECT_EQ(averageRanks({7, 7, 7}), (std::vector<double>{2, 2, 2}));
  EXPECT_TRUE(averageRanks({}).empty());
}

TEST(SpearmanRho, MonotoneRelationsGivePlusOrMinusOne) {
  EXPECT_DOUBLE_EQ(spearmanRho({1, 2, 3, 4}, {1, 8, 27, 64}), 1.0);
  EXPECT_DOUBLE_EQ(spearmanRho({1, 2, 3, 4}, {4, 3, 2, 1.5}), -1.0);
}

TEST(SpearmanRho, HandComputedCaseWithTies) {
  // y ranks {1, 2, 3.5, 5, 3.5}: Σdxdy = 8, Σdx² = 10, Σdy² = 9.5 → ρ = 8/√95
  // (scipy.stats.spearmanr gives 0.8207826816681233).
  EXPECT_NEAR(spearmanRho({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}), 8.0 / std::sqrt(95.0), 1e-14);
  EXPECT_NEAR(spearmanRho({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}), 0.8207826816681233, 1e-12);
  // ties in both: x ranks {1.5, 1.5, 3, 4}, y ranks {1, 2.5, 2.5, 4}, both means 2.5;
  // dx = {−1, −1, 0.5, 1.5}, dy = {−1.5, 0, 0, 1.5}: Σdxdy = 1.5 + 0 + 0 + 2.25 = 3.75,
  // Σdx² = 1 + 1 + 0.25 + 2.25 = 4.5, Σdy² = 2.25 + 0 + 0 + 2.25 = 4.5 → ρ = 3.75/4.5.
  EXPECT_NEAR(spearmanRho({1, 1, 2, 3}, {1, 2, 2, 3}), 3.75 / 4.5, 1e-14);
}

TEST(SpearmanRho, NoSpreadIsNaNAndBadSizesThrow) {
  EXPECT_TRUE(std::isnan(spearmanRho({1, 1, 1}, {1, 2, 3})));
  TAUEX_EXPECT_ERROR(spearmanRho({1, 2}, {1, 2, 3}), ErrorCode::kInvalidArgument, "spearman");
  TAUEX_EXPECT_ERROR(spearmanRho({1}, {1}), ErrorCode::kInvalidArgument, "spearman");
}

TEST(WilcoxonSignedRank, KnownValueWithoutTies) {
  // scipy.stats.wilcoxon documentation example (Darwin's data): W⁻ = 24, so W⁺ = 96;
  // n = 15: mean 60, variance 310, z = 36/√310; method="approx" gives p = 0.04088813291185591.
  const std::vector<double> d = {6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75};
  const std::vector<double> zero(d.size(), 0.0);
  const PairedTest t = wilcoxonSignedRank(d, zero);
  EXPECT_EQ(t.n, 15);
  EXPECT_DOUBLE_EQ(t.statistic, 96.0);
  EXPECT_NEAR(t.z, 36.0 / std::sqrt(310.0), 1e-12);
  EXPECT_NEAR(t.p_value, 0.040888132911855925, 1e-12);
  // swapping the samples flips the sign of z, not the p-value
  const PairedTest s = wilcoxonSignedRank(zero, d);
  EXPECT_DOUBLE_EQ(s.statistic, 24.0);
  EXPECT_NEAR(s.z, -t.z, 1e-12);
  EXPECT_NEAR(s.p_value, t.p_value, 1e-12);
}

TEST(WilcoxonSignedRank, ZerosDroppedAndTiesCorrected) {
  // d = {1, 1, −2, 3, 0}: n = 4, |d| ranks {1.5, 1.5, 3, 4}, W⁺ = 7, mean 5,
  // variance 4·5·9/24 − (2³ − 2)/48 = 7.375.
  const PairedTest t = wilcoxonSignedRank({2, 3, 1, 7, 5}, {1, 2, 3, 4, 5});
  EXPECT_EQ(t.n, 4);
  EXPECT_DOUBLE_EQ(t.statistic, 7.0);
  EXPECT_NEAR(t.z, 2.0 / std::sqrt(7.375), 1e-12);
  EXPECT_NEAR(t.p_value, 0.4614509878333608, 1e-12);
}

TEST(WilcoxonSignedRank, IdenticalSamplesAndBadSizes) {
  const PairedTest t = wilcoxonSignedRank({1, 2, 3}, {1, 2, 3});
  EXPECT_EQ(t.n, 0);
  EXPECT_EQ(t.p_value, 1.0);
  TAUEX_EXPECT_ERROR(wilcoxonSignedRank({1, 2}, {1}), ErrorCode::kInvalidArgument, "wilcoxon");
}

TEST(Mean, OfASampleAndOfNothing) {
  EXPECT_DOUBLE_EQ(mean({1, 2, 6}), 3.0);
  EXPECT_TRUE(std::isnan(mean({})));
}

}  // namespace
}  // namespace tauex::experiments
