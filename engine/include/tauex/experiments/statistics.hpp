#pragma once

#include <vector>

namespace tauex::experiments {

/// Ranks 1…n of `values` in ascending order; tied values share the average of the ranks they
/// span (e.g. {10, 20, 20, 30} → {1, 2.5, 2.5, 4}).
std::vector<double> averageRanks(const std::vector<double>& values);

/// Spearman's rank correlation ρ of x and y: the Pearson correlation of their average ranks
/// (correct with ties). NaN when either sample has no spread (all values tied).
/// \throws tauex::Error (invalid_argument) if the sizes differ or there are fewer than 2 values.
double spearmanRho(const std::vector<double>& x, const std::vector<double>& y);

/// A paired two-sided significance test.
struct PairedTest {
  int n = 0;             ///< pairs used (non-zero differences)
  double statistic = 0;  ///< W⁺, the sum of the ranks of the positive differences x − y
  double z = 0;          ///< normal score of W⁺ (0 when n = 0)
  double p_value = 1;    ///< two-sided p-value from the normal approximation
};

/// Wilcoxon signed-rank test of the paired samples x, y (H₀: the differences x − y are
/// symmetric about 0). Zero differences are dropped (Wilcoxon's method); |d| are ranked with
/// average ranks; W⁺ is compared with N(n(n+1)/4, n(n+1)(2n+1)/24 − Σ(t³−t)/48) (tie-corrected
/// variance, no continuity correction — scipy.stats.wilcoxon(method="approx")), p = erfc(|z|/√2).
/// The approximation is good from n ≈ 20 on.
/// \throws tauex::Error (invalid_argument) if the sizes differ.
PairedTest wilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y);

/// Arithmetic mean (NaN for an empty sample).
double mean(const std::vector<double>& values);

}  // namespace tauex::experiments
