#include "tauex/experiments/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "tauex/core/error.hpp"

namespace tauex::experiments {

std::vector<double> averageRanks(const std::vector<double>& values) {
  const std::size_t n = values.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return values[a] < values[b];
  });
  std::vector<double> ranks(n);
  std::size_t i = 0;
  while (i < n) {
    std::size_t j = i + 1;
    while (j < n && values[order[j]] == values[order[i]]) ++j;
    // positions i … j−1 hold ranks i+1 … j: their average is (i + 1 + j) / 2
    const double rank = 0.5 * static_cast<double>(i + 1 + j);
    for (std::size_t k = i; k < j; ++k) ranks[order[k]] = rank;
    i = j;
  }
  return ranks;
}

double spearmanRho(const std::vector<double>& x, const std::vector<double>& y) {
  TAUEX_CHECK(x.size() == y.size(), ErrorCode::kInvalidArgument, "spearman",
              "the samples have different sizes");
  TAUEX_CHECK(x.size() >= 2, ErrorCode::kInvalidArgument, "spearman", "needs at least 2 pairs");
  const std::vector<double> rx = averageRanks(x);
  const std::vector<double> ry = averageRanks(y);
  const double mx = mean(rx);
  const double my = mean(ry);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx == 0 || syy == 0) return std::numeric_limits<double>::quiet_NaN();
  return sxy / std::sqrt(sxx * syy);
}

PairedTest wilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y) {
  TAUEX_CHECK(x.size() == y.size(), ErrorCode::kInvalidArgument, "wilcoxon",
              "the samples have different sizes");
  std::vector<double> diff;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d = x[i] - y[i];
    if (d != 0) diff.push_back(d);
  }
  PairedTest t;
  t.n = static_cast<int>(diff.size());
  if (diff.empty()) return t;
  std::vector<double> magnitude(diff.size());
  for (std::size_t i = 0; i < diff.size(); ++i) magnitude[i] = std::abs(diff[i]);
  const std::vector<double> ranks = averageRanks(magnitude);
  for (std::size_t i = 0; i < diff.size(); ++i) {
    if (diff[i] > 0) t.statistic += ranks[i];
  }
  // tie correction: Σ (t³ − t) over groups of equal |d|
  std::vector<double> sorted = magnitude;
  std::sort(sorted.begin(), sorted.end());
  double ties = 0;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i + 1;
    while (j < sorted.size() && sorted[j] == sorted[i]) ++j;
    const double group = static_cast<double>(j - i);
    ties += group * group * group - group;
    i = j;
  }
  const double n = t.n;
  const double expected = n * (n + 1) / 4;
  const double variance = n * (n + 1) * (2 * n + 1) / 24 - ties / 48;
  if (variance <= 0) return t;
  t.z = (t.statistic - expected) / std::sqrt(variance);
  t.p_value = std::erfc(std::abs(t.z) / std::sqrt(2.0));
  return t;
}

double mean(const std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

}  // namespace tauex::experiments
