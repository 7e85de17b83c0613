#include "takeoff/biomech/rotation.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace takeoff {
namespace {

TEST(DecomposeSomersaultTiltTwist, RoundTripsRandomOrientations) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), tilt(-1.4, 1.4);
  for (int trial = 0; trial < 500; ++trial) {
    const double s = angle(rng), t = tilt(rng), w = angle(rng);
    const Eigen::Matrix3d m = (Eigen::AngleAxisd(s, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(w, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    const SomersaultTiltTwist d = DecomposeSomersaultTiltTwist(m);
    ASSERT_NEAR(d.somersault_rad, s, 1e-9);
    ASSERT_NEAR(d.tilt_rad, t, 1e-9);
    ASSERT_NEAR(d.twist_rad, w, 1e-9);
  }
}

TEST(DecomposeSomersaultTiltTwist, NearZeroAngle) {
  const SomersaultTiltTwist d = DecomposeSomersaultTiltTwist(Eigen::Matrix3d::Identity());
  EXPECT_EQ(d.somersault_rad, 0.0);
  EXPECT_EQ(d.tilt_rad, 0.0);
  EXPECT_EQ(d.twist_rad, 0.0);
}

TEST(WorldFromSomersaultReference, IsHorizontalLateralAndVerticalUp) {
  const Eigen::Quaterniond leaning(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()));
  const Eigen::Matrix3d r = WorldFromSomersaultReference(leaning);
  EXPECT_NEAR(r.col(1).z(), 0.0, 1e-12);
  EXPECT_TRUE(r.col(2).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  // Lateral axis vertical (lying on the side): falls back to the forward axis.
  const Eigen::Quaterniond side(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(WorldFromSomersaultReference(side).determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace takeoff
