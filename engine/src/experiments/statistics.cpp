#include "tauex/experiments/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <boost/math/distributions/students_t.hpp>

#include "tauex/core/error.hpp"

namespace tauex::experiments {

namespace {

// Σ (t³ − t) over the groups of equal values of a sample.
double tieSum(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  double ties = 0;
  for (std::size_t i = 0; i < values.size();) {
    std::size_t j = i + 1;
    while (j < values.size() && values[j] == values[i]) ++j;
    const double group = static_cast<double>(j - i);
    ties += group * group * group - group;
    i = j;
  }
  return ties;
}

// Number of arrangements of m x's and n y's with U = u, for u = 0 … m·n (Mann & Whitney's
// recurrence f(u; m, n) = f(u − n; m − 1, n) + f(u; m, n − 1)), as doubles: exact up to 2⁵³.
std::vector<double> exactUCounts(int m, int n) {
  // counts[j][u] holds f(u; i, j) for the current i.
  std::vector<std::vector<double>> counts(n + 1);
  for (int j = 0; j <= n; ++j) counts[j].assign(1, 1.0);  // i = 0: only U = 0
  for (int i = 1; i <= m; ++i) {
    std::vector<std::vector<double>> next(n + 1);
    next[0].assign(1, 1.0);  // j = 0: only U = 0
    for (int j = 1; j <= n; ++j) {
      next[j].assign(static_cast<std::size_t>(i * j) + 1, 0.0);
      for (std::size_t u = 0; u < next[j].size(); ++u) {
        // the largest value is an x (it beats all j y's) or a y
        if (u >= static_cast<std::size_t>(j) && u - j < counts[j].size()) {
          next[j][u] += counts[j][u - j];
        }
        if (u < next[j - 1].size()) next[j][u] += next[j - 1][u];
      }
    }
    counts = std::move(next);
  }
  return counts[n];
}

// The indices of `values` in ascending order of value, ties in index order.
std::vector<std::size_t> ascendingOrder(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return values[a] < values[b];
  });
  return order;
}

}  // namespace

std::vector<double> averageRanks(const std::vector<double>& values) {
  const std::size_t n = values.size();
  const std::vector<std::size_t> order = ascendingOrder(values);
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
  const double ties = tieSum(magnitude);  // tie correction: Σ (t³ − t) over groups of equal |d|
  const double n = t.n;
  const double expected = n * (n + 1) / 4;
  const double variance = n * (n + 1) * (2 * n + 1) / 24 - ties / 48;
  if (variance <= 0) return t;
  t.z = (t.statistic - expected) / std::sqrt(variance);
  t.p_value = std::erfc(std::abs(t.z) / std::sqrt(2.0));
  return t;
}

TwoSampleTest mannWhitneyU(const std::vector<double>& x, const std::vector<double>& y) {
  TAUEX_CHECK(!x.empty() && !y.empty(), ErrorCode::kInvalidArgument, "mann_whitney",
              "needs at least one value in each sample");
  std::vector<double> pooled = x;
  pooled.insert(pooled.end(), y.begin(), y.end());
  const std::vector<double> ranks = averageRanks(pooled);
  TwoSampleTest t;
  double rank_sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i) rank_sum += ranks[i];
  const int size_x = static_cast<int>(x.size()), size_y = static_cast<int>(y.size());
  const double nx = size_x, ny = size_y, n = nx + ny;
  t.statistic = rank_sum - nx * (nx + 1) / 2;
  t.effect = t.statistic / (nx * ny);
  const double ties = tieSum(pooled);
  if (ties == 0 && std::min(size_x, size_y) <= 8) {
    const std::vector<double> counts = exactUCounts(size_x, size_y);
    const auto u = static_cast<std::size_t>(std::llround(t.statistic));
    double total = 0, below = 0, above = 0;
    for (std::size_t k = 0; k < counts.size(); ++k) {
      total += counts[k];
      if (k <= u) below += counts[k];
      if (k >= u) above += counts[k];
    }
    t.exact = true;
    t.p_value = std::min(1.0, 2 * std::min(below, above) / total);
    return t;
  }
  const double expected = nx * ny / 2;
  const double variance = nx * ny / 12 * ((n + 1) - ties / (n * (n - 1)));
  if (variance <= 0) return t;  // every value tied
  const double deviation = t.statistic - expected;
  const double corrected =
      deviation > 0 ? std::max(0.0, deviation - 0.5) : std::min(0.0, deviation + 0.5);
  t.z = corrected / std::sqrt(variance);
  t.p_value = std::min(1.0, std::erfc(std::abs(t.z) / std::sqrt(2.0)));
  return t;
}

std::vector<double> holmAdjust(const std::vector<double>& p_values) {
  const std::size_t m = p_values.size();
  const std::vector<std::size_t> order = ascendingOrder(p_values);
  std::vector<double> adjusted(m);
  double running = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const double scaled = std::min(1.0, static_cast<double>(m - i) * p_values[order[i]]);
    running = std::max(running, scaled);
    adjusted[order[i]] = running;
  }
  return adjusted;
}

double mean(const std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double studentT975(int dof) {
  TAUEX_CHECK(dof >= 1, ErrorCode::kInvalidArgument, "dof", "must be at least 1");
  return boost::math::quantile(boost::math::students_t(static_cast<double>(dof)), 0.975);
}

SampleStats sampleStats(const std::vector<double>& values) {
  TAUEX_CHECK(!values.empty(), ErrorCode::kInvalidArgument, "values", "needs at least one value");
  SampleStats s;
  s.n = static_cast<int>(values.size());
  s.mean = mean(values);
  if (s.n < 2) return s;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(ss / (s.n - 1));
  s.ci95 = studentT975(s.n - 1) * s.std / std::sqrt(static_cast<double>(s.n));
  return s;
}

}  // namespace tauex::experiments
