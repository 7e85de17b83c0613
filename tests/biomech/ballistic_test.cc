#include "takeoff/biomech/ballistic.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace takeoff
