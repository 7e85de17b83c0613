#include "takeoff/geom/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace takeoff {
namespace {

Eigen::Vector3d RandomVector(std::mt19937* rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
}

TEST(RotationVector, RoundTripsThroughQuaternion) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 1000; ++trial) {
    Eigen::Vector3d w = RandomVector(&rng, 1.0);
    if (w.norm() > 3.1) w *= 3.1 / w.norm();
    const Eigen::Vector3d back = RotationVectorFromQuaternion(QuaternionFromRotationVector(w));
    ASSERT_LT((back - w).norm(), 1e-10) << w.transpose();
  }
}

TEST(RotationVector, MatchesEigenAngleAxis) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d w = RandomVector(&rng, 1.5);
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    ASSERT_LT((QuaternionFromRotationVector(w).toRotationMatrix() - expected).norm(), 1e-12);
  }
}

TEST(RotationVector, NearZeroAngle) {
  for (double angle : {0.0, 1e-14, 1e-9, 1e-6, 1e-5, 1e-4}) {
    const Eigen::Vector3d w = angle * Eigen::Vector3d(0.6, -0.8, 0.0);
    const Eigen::Quaterniond q = QuaternionFromRotationVector(w);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_NEAR(q.vec().x(), std::sin(angle / 2) * 0.6, 1e-18 + 1e-15 * angle);
    EXPECT_LT((RotationVectorFromQuaternion(q) - w).norm(), 1e-15 + 1e-12 * angle);
  }
  // -q is the same rotation.
  const Eigen::Quaterniond q = QuaternionFromRotationVector(Eigen::Vector3d(1e-7, 0, 0));
  const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_NEAR(RotationVectorFromQuaternion(minus_q).x(), 1e-7, 1e-20);
}

TEST(LeftJacobianSO3, MatchesNumericDerivative) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d w = trial < 10 ? RandomVector(&rng, 1e-7) : RandomVector(&rng, 1.0);
    const Eigen::Vector3d p = RandomVector(&rng, 1.0);
    const Eigen::Matrix3d analytic =
        -Skew(QuaternionFromRotationVector(w) * p) * LeftJacobianSO3(w);
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6;
      Eigen::Vector3d dw = Eigen::Vector3d::Zero();
      dw[k] = h;
      const Eigen::Vector3d numeric = (QuaternionFromRotationVector(w + dw) * p -
                                       QuaternionFromRotationVector(w - dw) * p) /
                                      (2 * h);
      ASSERT_LT((analytic.col(k) - numeric).norm(), 1e-8 * (1 + numeric.norm()));
    }
  }
}

TEST(Euler, RoundTripsForEveryTaitBryanSequence) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> a(-3.1, 3.1);
  std::uniform_real_distribution<double> b(-1.5, 1.5);
  const std::array<std::array<Axis, 3>, 6> sequences = {{{Axis::kX, Axis::kY, Axis::kZ},
                                                         {Axis::kX, Axis::kZ, Axis::kY},
                                                         {Axis::kY, Axis::kX, Axis::kZ},
                                                         {Axis::kY, Axis::kZ, Axis::kX},
                                                         {Axis::kZ, Axis::kX, Axis::kY},
                                                         {Axis::kZ, Axis::kY, Axis::kX}}};
  for (const auto& axes : sequences) {
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d angles(a(rng), b(rng), a(rng));
      const Eigen::Matrix3d r = RotationFromEuler(axes, angles).toRotationMatrix();
      const Eigen::Vector3d back = EulerFromRotation(axes, r);
      ASSERT_LT((back - angles).norm(), 1e-9) << angles.transpose() << " / " << back.transpose();
    }
  }
}

TEST(Euler, GimbalLockStillReproducesTheRotation) {
  const std::array<Axis, 3> axes = {Axis::kX, Axis::kY, Axis::kZ};
  for (double b : {M_PI / 2, -M_PI / 2}) {
    const Eigen::Matrix3d r = RotationFromEuler(axes, Eigen::Vector3d(0.3, b, 0.2)).toRotationMatrix();
    const Eigen::Vector3d back = EulerFromRotation(axes, r);
    EXPECT_LT((RotationFromEuler(axes, back).toRotationMatrix() - r).norm(), 1e-9);
    EXPECT_EQ(back[2], 0.0);
  }
}

}  // namespace
}  // namespace takeoff
