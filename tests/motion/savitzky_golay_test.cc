#include "takeoff/motion/savitzky_golay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "takeoff/core/error.h"

namespace takeoff {
namespace {

// A polynomial with its exact derivatives.
struct Polynomial {
  std::vector<double> coefficients;  // c0 + c1 t + c2 t² + ...
  double Value(double t) const {
    double sum = 0.0;
    for (size_t k = coefficients.size(); k-- > 0;) sum = sum * t + coefficients[k];
    return sum;
  }
  double First(double t) const {
    double sum = 0.0;
    for (size_t k = coefficients.size(); k-- > 1;) sum = sum * t + k * coefficients[k];
    return sum;
  }
  double Second(double t) const {
    double sum = 0.0;
    for (size_t k = coefficients.size(); k-- > 2;) sum = sum * t + k * (k - 1) * coefficients[k];
    return sum;
  }
};

Polynomial RandomPolynomial(int degree, std::mt19937* rng) {
  std::uniform_real_distribution<double> coefficient(-2.0, 2.0);
  Polynomial p;
  for (int k = 0; k <= degree; ++k) p.coefficients.push_back(coefficient(*rng));
  return p;
}

TEST(SavitzkyGolayFilter, ExactOnPolynomialsUpToTheOrderIncludingTheEnds) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    SavitzkyGolayFilter::Options options;
    options.half_window = std::uniform_int_distribution<int>(1, 6)(rng);
    options.polynomial_order =
        std::uniform_int_distribution<int>(0, std::min(4, 2 * options.half_window))(rng);
    const SavitzkyGolayFilter filter(options);
    const double fps = std::uniform_real_distribution<double>(25.0, 240.0)(rng);
    const int num_frames = std::uniform_int_distribution<int>(15, 80)(rng);
    const Polynomial p = RandomPolynomial(options.polynomial_order, &rng);
    std::vector<double> samples(num_frames);
    for (int f = 0; f < num_frames; ++f) samples[f] = p.Value(f / fps);
    const SignalDerivatives d = filter.Apply(samples, std::vector<bool>(num_frames, true), fps);
    for (int f = 0; f < num_frames; ++f) {
      const double t = f / fps;
      ASSERT_NEAR(d.value(0, f), p.Value(t), 1e-8) << "trial " << trial << " frame " << f;
      if (options.polynomial_order >= 1) {
        ASSERT_TRUE(d.first_valid[f]);
        ASSERT_NEAR(d.first(0, f), p.First(t), 1e-6 * fps);
      }
      if (options.polynomial_order >= 2) {
        ASSERT_TRUE(d.second_valid[f]);
        ASSERT_NEAR(d.second(0, f), p.Second(t), 1e-5 * fps * fps);
      }
    }
  }
}

TEST(SavitzkyGolayFilter, ReducesWhiteNoise) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  const int num_frames = 2000;
  std::vector<double> samples(num_frames);
  for (double& s : samples) s = noise(rng);
  const SavitzkyGolayFilter filter({.half_window = 4, .polynomial_order = 2});
  const SignalDerivatives d = filter.Apply(samples, std::vector<bool>(num_frames, true), 30.0);
  double sum_squares = 0.0;
  for (int f = 0; f < num_frames; ++f) sum_squares += d.value(0, f) * d.value(0, f);
  const double rms = std::sqrt(sum_squares / num_frames);
  // Quadratic fit over 9 samples: noise gain sqrt(59/231) ≈ 0.51 at the centre.
  EXPECT_LT(rms, 0.6 * 0.01);
  EXPECT_GT(rms, 0.4 * 0.01);
}

TEST(SavitzkyGolayFilter, DoesNotDifferentiateAcrossGaps) {
  // Two different lines separated by one lost frame (which holds NaN).
  const double fps = 50.0;
  std::vector<double> samples;
  std::vector<bool> valid;
  for (int f = 0; f < 20; ++f) {
    samples.push_back(1.0 + 2.0 * f / fps);
    valid.push_back(true);
  }
  samples.push_back(std::nan(""));
  valid.push_back(false);
  for (int f = 21; f < 40; ++f) {
    samples.push_back(5.0 - 3.0 * f / fps);
    valid.push_back(true);
  }
  const SavitzkyGolayFilter filter({.half_window = 3, .polynomial_order = 2});
  const SignalDerivatives d = filter.Apply(samples, valid, fps);
  EXPECT_FALSE(d.valid[20]);
  EXPECT_FALSE(d.first_valid[20]);
  for (int f = 0; f < 40; ++f) {
    if (f == 20) continue;
    ASSERT_TRUE(std::isfinite(d.value(0, f)));
    ASSERT_NEAR(d.value(0, f), samples[f], 1e-9) << f;
    ASSERT_NEAR(d.first(0, f), f < 20 ? 2.0 : -3.0, 1e-7) << f;
    ASSERT_NEAR(d.second(0, f), 0.0, 1e-5) << f;
  }
}

TEST(SavitzkyGolayFilter, ShortRunLowersTheOrderAndFlagsMissingDerivatives) {
  // Runs of 1 and 2 valid frames between lost ones.
  const std::vector<double> samples = {4.0, 0.0, 1.0, 2.0, 0.0};
  const std::vector<bool> valid = {true, false, true, true, false};
  const SavitzkyGolayFilter filter({.half_window = 2, .polynomial_order = 2});
  const SignalDerivatives d = filter.Apply(samples, valid, 10.0);
  EXPECT_DOUBLE_EQ(d.value(0, 0), 4.0);
  EXPECT_FALSE(d.first_valid[0]);
  EXPECT_FALSE(d.second_valid[0]);
  EXPECT_NEAR(d.value(0, 2), 1.0, 1e-12);
  EXPECT_TRUE(d.first_valid[2]);
  EXPECT_NEAR(d.first(0, 2), 10.0, 1e-9);
  EXPECT_FALSE(d.second_valid[2]);
}

TEST(SavitzkyGolayFilter, RejectsBadOptionsNamingTheField) {
  EXPECT_THROW(SavitzkyGolayFilter({.half_window = 0, .polynomial_order = 0}), InvalidOptions);
  try {
    SavitzkyGolayFilter({.half_window = 1, .polynomial_order = 3});
    FAIL() << "expected InvalidOptions";
  } catch (const InvalidOptions& e) {
    EXPECT_STREQ(e.what(),
                 "polynomial_order = 3; violated constraint polynomial_order <= 2 * half_window");
  }
  const SavitzkyGolayFilter filter({});
  EXPECT_THROW(filter.Apply(std::vector<double>{1.0}, {true}, 0.0), InvalidOptions);
  EXPECT_THROW(filter.Apply(std::vector<double>{1.0}, {true, true}, 30.0), InvalidOptions);
}

}  // namespace
}  // namespace takeoff
