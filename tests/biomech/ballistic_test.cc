#include "takeoff/biomech/ballistic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "takeoff/core/error.h"

namespace takeoff {
namespace {

TEST(FitBallistic, ExactOnFreeFlightAndAveragesNoise) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d p0(uniform(rng), 4 + uniform(rng), 1.0 + 0.1 * uniform(rng));
    const Eigen::Vector3d v0(2 * uniform(rng), 2 * uniform(rng), 3.0 + uniform(rng));
    std::vector<double> times;
    std::vector<Eigen::Vector3d> positions;
    for (int f = 0; f < 20; ++f) {
      const double t = 0.3 + f / 50.0;
      times.push_back(t);
      Eigen::Vector3d p = p0 + v0 * (t - 0.3);
      p.z() -= 0.5 * kStandardGravityMps2 * (t - 0.3) * (t - 0.3);
      positions.push_back(p);
    }
    const BallisticFit fit = FitBallistic(times, positions);
    ASSERT_LT((fit.PositionAt(0.3) - p0).norm(), 1e-9);
    ASSERT_LT((fit.VelocityAt(0.3) - v0).norm(), 1e-9);
    ASSERT_LT(fit.rms_residual_m, 1e-9);
    ASSERT_NEAR(fit.ApexHeight(), p0.z() + v0.z() * v0.z() / (2 * kStandardGravityMps2), 1e-9);
    ASSERT_NEAR(*fit.TimeAtHeight(p0.z(), true), 0.3, 1e-9);
    ASSERT_NEAR(*fit.TimeAtHeight(p0.z(), false), 0.3 + 2 * v0.z() / kStandardGravityMps2, 1e-9);
    ASSERT_FALSE(fit.TimeAtHeight(fit.ApexHeight() + 0.01, true).has_value());
  }
}

TEST(FitBallistic, RejectsTooFewSamples) {
  EXPECT_THROW(FitBallistic({0.0}, {Eigen::Vector3d::Zero()}), InvalidOptions);
  EXPECT_THROW(FitBallistic({0.0, 0.0}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}),
               InvalidOptions);
  EXPECT_THROW(FitBallistic({0.0, 1.0}, {Eigen::Vector3d::Zero()}), InvalidOptions);
}

// Samples of a free flight from p0, v0 at 60 fps, t in [0, 0.6].
void FreeFlight(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, std::vector<double>* times,
                std::vector<Eigen::Vector3d>* positions) {
  for (int f = 0; f <= 36; ++f) {
    const double t = f / 60.0;
    times->push_back(t);
    Eigen::Vector3d p = p0 + v0 * t;
    p.z() -= 0.5 * kStandardGravityMps2 * t * t;
    positions->push_back(p);
  }
}

TEST(FitBallisticRobust, EqualsTheLeastSquaresFitWithoutOutliers) {
  std::vector<double> times;
  std::vector<Eigen::Vector3d> positions;
  FreeFlight({0.2, 4.0, 1.0}, {0.8, -0.3, 3.0}, &times, &positions);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.004);
  for (Eigen::Vector3d& p : positions) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const BallisticFit plain = FitBallistic(times, positions);
  // Huber's loss leaves a sample at less than 1.345 σ alone; with Gaussian
  // noise a few lie beyond, so the fits agree to a fraction of the noise.
  const BallisticFit robust =
      FitBallisticRobust(times, positions, std::vector<double>(times.size(), 1.0), {});
  EXPECT_LT((robust.VelocityAt(0.0) - plain.VelocityAt(0.0)).norm(), 0.02);
  EXPECT_LT((robust.PositionAt(0.0) - plain.PositionAt(0.0)).norm(), 0.002);
  EXPECT_NEAR(robust.robust_scale_m.z(), 0.004, 0.0015);
}

TEST(FitBallisticRobust, IgnoresOutlierFramesThatPullTheLeastSquaresFit) {
  const Eigen::Vector3d p0(0.2, 4.0, 1.0), v0(0.8, -0.3, 3.0);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.005);
  double worst_robust = 0.0, worst_plain = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> times;
    std::vector<Eigen::Vector3d> positions;
    FreeFlight(p0, v0, &times, &positions);
    for (Eigen::Vector3d& p : positions) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    // Three frames of a tracker that lost the body's shape: the COM 25 cm
    // off, mostly in depth (y) and height, near the end of the flight.
    for (const int f : {28, 29, 30}) positions[f] += Eigen::Vector3d(0.05, 0.25, -0.25);
    const BallisticFit plain = FitBallistic(times, positions);
    const BallisticFit robust =
        FitBallisticRobust(times, positions, std::vector<double>(times.size(), 1.0), {});
    worst_plain = std::max(worst_plain, (plain.VelocityAt(0.0) - v0).norm());
    worst_robust = std::max(worst_robust, (robust.VelocityAt(0.0) - v0).norm());
  }
  std::printf("take-off velocity error, worst of 20: least squares %.3f m/s, robust %.3f m/s\n",
              worst_plain, worst_robust);
  EXPECT_GT(worst_plain, 0.15);   // the outliers spoil the least-squares take-off velocity
  EXPECT_LT(worst_robust, 0.05);  // robustly, the 34 good frames decide
}

TEST(FitBallisticRobust, WeightsByConfidenceAndDropsZeroWeights) {
  std::vector<double> times;
  std::vector<Eigen::Vector3d> positions;
  const Eigen::Vector3d v0(0.8, -0.3, 3.0);
  FreeFlight({0.2, 4.0, 1.0}, v0, &times, &positions);
  std::vector<double> weights(times.size(), 1.0);
  positions[10].z() += 1.0;  // a wild frame the tracker had no confidence in
  weights[10] = 0.0;
  const BallisticFit fit = FitBallisticRobust(times, positions, weights, {});
  EXPECT_LT((fit.VelocityAt(0.0) - v0).norm(), 1e-6);
  weights.assign(times.size(), -1.0);
  EXPECT_THROW(FitBallisticRobust(times, positions, weights, {}), InvalidOptions);
  weights.assign(times.size(), 0.0);
  EXPECT_THROW(FitBallisticRobust(times, positions, weights, {}), InvalidOptions);
  EXPECT_THROW(FitBallisticRobust(times, positions, {1.0}, {}), InvalidOptions);
  RobustBallisticOptions bad;
  bad.huber_k = 0.0;
  EXPECT_THROW(FitBallisticRobust(times, positions, std::vector<double>(times.size(), 1.0), bad),
               InvalidOptions);
}

}  // namespace
}  // namespace takeoff
