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

/// An unpaired two-sided significance test of two independent samples.
struct TwoSampleTest {
  double statistic = 0;  ///< U of the first sample: pairs (x_i, y_j) with x_i > y_j, ties ½
  double effect = 0.5;   ///< U / (n_x·n_y): the probability that an x exceeds a y (ties ½)
  double z = 0;          ///< normal score of U (0 for the exact test)
  double p_value = 1;    ///< two-sided p-value
  bool exact = false;    ///< p from the exact distribution of U, not the normal approximation
};

/// Two-sided Mann–Whitney U (Wilcoxon rank-sum) test of H₀: x and y come from the same
/// distribution. U of x is its rank sum in the pooled sample (average ranks for ties) less
/// n_x(n_x+1)/2. As scipy.stats.mannwhitneyu(method="auto"): with no ties and a sample of at
/// most 8 values p is exact (2·min(P(U ≤ u), P(U ≥ u)) under H₀, capped at 1); otherwise U is
/// compared with N(n_x·n_y/2, n_x·n_y/12·(n+1 − Σ(t³−t)/(n(n−1)))) with a continuity
/// correction of ½, p = erfc(|z|/√2). p is 1 when every value is tied.
/// \throws tauex::Error (invalid_argument) if either sample is empty.
TwoSampleTest mannWhitneyU(const std::vector<double>& x, const std::vector<double>& y);

/// Holm's step-down adjustment of a family of p-values for multiple comparisons: with the
/// p-values in ascending order p₍₁₎ ≤ … ≤ p₍ₘ₎, p̃₍ᵢ₎ = max over j ≤ i of min(1, (m − j + 1)·p₍ⱼ₎).
/// Rejecting where p̃ < α controls the family-wise error rate at α. Returned in input order.
std::vector<double> holmAdjust(const std::vector<double>& p_values);

/// Arithmetic mean (NaN for an empty sample).
double mean(const std::vector<double>& values);

/// Mean, sample standard deviation and the half-width of the 95 % confidence interval of the
/// mean (Student t, n − 1 degrees of freedom) of one sample; std and ci95 are 0 for n = 1.
struct SampleStats {
  double mean = 0.0;
  double std = 0.0;
  double ci95 = 0.0;
  int n = 0;
};

/// \throws tauex::Error (invalid_argument) for an empty sample.
SampleStats sampleStats(const std::vector<double>& values);

/// The 97.5 % quantile of Student's t with `dof` ≥ 1 degrees of freedom (the factor of a
/// two-sided 95 % interval), from Boost.Math's students_t.
/// \throws tauex::Error (invalid_argument) if dof < 1.
double studentT975(int dof);

}  // namespace tauex::experiments
