#include "takeoff/core/statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace takeoff {
namespace {

TEST(Median, OddCountIsTheMiddleValue) { EXPECT_EQ(Median({5.0, 1.0, 3.0}), 3.0); }

TEST(Median, EvenCountIsTheMeanOfTheTwoMiddleValues) {
  EXPECT_EQ(Median({4.0, 1.0, 2.0, 8.0}), 3.0);
}

TEST(Median, EmptyIsNaN) { EXPECT_TRUE(std::isnan(Median({}))); }

TEST(UpperMedian, OddCountIsTheMiddleValue) { EXPECT_EQ(UpperMedian({5.0, 1.0, 3.0}), 3.0); }

TEST(UpperMedian, EvenCountIsTheUpperOfTheTwoMiddleValues) {
  EXPECT_EQ(UpperMedian({4.0, 1.0, 2.0, 8.0}), 4.0);
  EXPECT_EQ(UpperMedian({2.0, 1.0}), 2.0);
}

TEST(UpperMedian, SingleValueIsItself) { EXPECT_EQ(UpperMedian({-0.25}), -0.25); }

TEST(UpperMedian, EmptyIsNaN) { EXPECT_TRUE(std::isnan(UpperMedian({}))); }

// Both medians against a full sort, over random sizes, ties and orders.
TEST(Medians, MatchTheSortedDefinitionUnderRandomOrders) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = std::uniform_int_distribution<int>(1, 40)(rng);
    std::vector<double> values(n);
    // Few distinct values, so ties are common.
    for (double& v : values) v = std::uniform_int_distribution<int>(-5, 5)(rng) * 0.5;
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    const double upper = sorted[n / 2];
    const double middle = n % 2 == 1 ? upper : 0.5 * (sorted[n / 2 - 1] + upper);
    ASSERT_EQ(UpperMedian(values), upper) << "n = " << n;
    ASSERT_EQ(Median(values), middle) << "n = " << n;
    std::shuffle(values.begin(), values.end(), rng);
    ASSERT_EQ(UpperMedian(values), upper) << "n = " << n << ", shuffled";
  }
}

}  // namespace
}  // namespace takeoff
