#include "takeoff/motion/causal_differentiator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "takeoff/core/error.h"

namespace takeoff {
namespace {

TEST(CausalDifferentiator, ExactOnPolynomialsUpToTheOrderWithNoDelay) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coefficient(-3.0, 3.0);
  for (int trial = 0; trial < 30; ++trial) {
    const double fps = 60.0;
    const double c0 = coefficient(rng), c1 = coefficient(rng), c2 = coefficient(rng);
    CausalDifferentiator differentiator({.history_frames = 7, .polynomial_order = 2}, 1, fps);
    for (int f = 0; f < 30; ++f) {
      const double t = f / fps;
      Eigen::VectorXd sample(1);
      sample << c0 + c1 * t + c2 * t * t;
      differentiator.Update(sample, true);
      ASSERT_NEAR(differentiator.value()(0), sample(0), 1e-9);
      if (f >= 2) {
        ASSERT_TRUE(differentiator.has_second());
        ASSERT_NEAR(differentiator.first()(0), c1 + 2.0 * c2 * t, 1e-6);
        ASSERT_NEAR(differentiator.second()(0), 2.0 * c2, 1e-4);
      }
    }
  }
}

TEST(CausalDifferentiator, LagIsBoundedByTheDelay) {
  // A 2 Hz sine at 60 fps: the estimate with delay d follows the signal d
  // frames late, to within a small fraction of the amplitude.
  const double fps = 60.0;
  for (const int delay : {0, 2, 4}) {
    CausalDifferentiator differentiator(
        {.history_frames = 9, .polynomial_order = 2, .delay_frames = delay}, 1, fps);
    double max_error = 0.0;
    for (int f = 0; f < 240; ++f) {
      Eigen::VectorXd sample(1);
      sample << std::sin(2.0 * std::numbers::pi * 2.0 * f / fps);
      differentiator.Update(sample, true);
      if (f < 20) continue;
      const double delayed = std::sin(2.0 * std::numbers::pi * 2.0 * (f - delay) / fps);
      max_error = std::max(max_error, std::abs(differentiator.value()(0) - delayed));
    }
    EXPECT_LT(max_error, 0.03) << "delay " << delay;
  }
}

TEST(CausalDifferentiator, DelayReducesNoise) {
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto rms_for_delay = [&](int delay) {
    CausalDifferentiator differentiator(
        {.history_frames = 9, .polynomial_order = 2, .delay_frames = delay}, 1, 30.0);
    double sum_squares = 0.0;
    int count = 0;
    for (int f = 0; f < 3000; ++f) {
      Eigen::VectorXd sample(1);
      sample << noise(rng);
      differentiator.Update(sample, true);
      if (f >= 9) {
        sum_squares += differentiator.value()(0) * differentiator.value()(0);
        ++count;
      }
    }
    return std::sqrt(sum_squares / count);
  };
  const double rms_live = rms_for_delay(0);
  const double rms_delayed = rms_for_delay(4);
  EXPECT_LT(rms_live, 1.0);
  EXPECT_LT(rms_delayed, 0.7 * rms_live);
}

TEST(CausalDifferentiator, LostFrameClearsTheHistory) {
  CausalDifferentiator differentiator({.history_frames = 5, .polynomial_order = 1}, 1, 10.0);
  Eigen::VectorXd sample(1);
  for (int f = 0; f < 5; ++f) {
    sample << f;
    differentiator.Update(sample, true);
  }
  EXPECT_NEAR(differentiator.first()(0), 10.0, 1e-9);
  differentiator.Update(sample, false);
  EXPECT_FALSE(differentiator.has_value());
  sample << 100.0;
  differentiator.Update(sample, true);
  EXPECT_TRUE(differentiator.has_value());
  EXPECT_FALSE(differentiator.has_first());
  EXPECT_DOUBLE_EQ(differentiator.value()(0), 100.0);
}

TEST(CausalDifferentiator, RejectsBadOptions) {
  EXPECT_THROW(CausalDifferentiator({.history_frames = 2, .polynomial_order = 2}, 1, 30.0),
               InvalidOptions);
  EXPECT_THROW(CausalDifferentiator({.history_frames = 4, .polynomial_order = 1, .delay_frames = 4},
                                    1, 30.0),
               InvalidOptions);
  EXPECT_THROW(CausalDifferentiator({}, 0, 30.0), InvalidOptions);
}

}  // namespace
}  // namespace takeoff
