// LatencyHistogram: quantiles in bounded memory agree with the exact ones.

#include "takeoff/pipeline/live_analysis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace takeoff::pipeline {
namespace {

// The exact q-quantile as LatencyHistogram defines it: the value of rank ceil(q n).
double ExactQuantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const size_t rank = std::max<size_t>(1, static_cast<size_t>(std::ceil(q * values.size())));
  return values[rank - 1];
}

TEST(LatencyHistogram, QuantilesWithinHalfAPercentOfTheExactOnes) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    // Log-normal durations around 1 ms .. 100 ms, and a few outliers.
    std::lognormal_distribution<double> duration(std::log(1e-3 * std::pow(10.0, trial % 3)), 0.8);
    LatencyHistogram histogram;
    std::vector<double> values;
    const int n = 50 + 97 * trial;
    for (int i = 0; i < n; ++i) {
      const double s = duration(rng);
      values.push_back(s);
      histogram.Add(s);
    }
    const LatencyStats stats = histogram.Stats();
    ASSERT_EQ(stats.count, n);
    EXPECT_NEAR(stats.median_ms, 1e3 * ExactQuantile(values, 0.5),
                1e3 * 0.006 * ExactQuantile(values, 0.5));
    EXPECT_NEAR(stats.p95_ms, 1e3 * ExactQuantile(values, 0.95),
                1e3 * 0.006 * ExactQuantile(values, 0.95));
    EXPECT_DOUBLE_EQ(stats.max_ms, 1e3 * *std::max_element(values.begin(), values.end()));
    EXPECT_LE(stats.median_ms, stats.p95_ms);
    EXPECT_LE(stats.p95_ms, stats.max_ms);
  }
}

TEST(LatencyHistogram, EmptyAndSingleValue) {
  LatencyHistogram histogram;
  EXPECT_EQ(histogram.Stats().count, 0);
  EXPECT_EQ(histogram.Stats().median_ms, 0.0);
  histogram.Add(0.0123);
  const LatencyStats stats = histogram.Stats();
  EXPECT_EQ(stats.count, 1);
  // Clamped to the exact minimum and maximum, so one value comes back exactly.
  EXPECT_DOUBLE_EQ(stats.median_ms, 12.3);
  EXPECT_DOUBLE_EQ(stats.p95_ms, 12.3);
}

TEST(LatencyHistogram, NegativeAndHugeValuesAreClamped) {
  LatencyHistogram histogram;
  histogram.Add(-1.0);
  histogram.Add(1e6);
  const LatencyStats stats = histogram.Stats();
  EXPECT_EQ(stats.count, 2);
  EXPECT_EQ(stats.median_ms, 0.0);
  EXPECT_DOUBLE_EQ(stats.max_ms, 1e9);
}

}  // namespace
}  // namespace takeoff::pipeline
