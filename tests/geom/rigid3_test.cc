#include "takeoff/geom/rigid3.h"

#include <gtest/gtest.h>

#include <random>

#include "takeoff/geom/rotation.h"

namespace takeoff {
namespace {

Rigid3d RandomRigid(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d w(n(*rng), n(*rng), n(*rng));
  return Rigid3d(QuaternionFromRotationVector(w), Eigen::Vector3d(n(*rng), n(*rng), n(*rng)));
}

TEST(Rigid3d, CompositionReadsRightToLeft) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 100; ++trial) {
    const Rigid3d a_from_b = RandomRigid(&rng);
    const Rigid3d b_from_c = RandomRigid(&rng);
    const Eigen::Vector3d p_in_c(0.3, -0.2, 1.1);
    const Eigen::Vector3d expected = a_from_b * (b_from_c * p_in_c);
    ASSERT_LT(((a_from_b * b_from_c) * p_in_c - expected).norm(), 1e-12);
    const Eigen::Matrix<double, 3, 4> m = a_from_b.ToMatrix();
    ASSERT_LT((m.leftCols<3>() * p_in_c + m.col(3) - a_from_b * p_in_c).norm(), 1e-12);
  }
}

TEST(Rigid3d, InverseUndoes) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    const Rigid3d a_from_b = RandomRigid(&rng);
    const Rigid3d identity = a_from_b.Inverse() * a_from_b;
    ASSERT_LT(identity.translation.norm(), 1e-12);
    ASSERT_NEAR(std::abs(identity.rotation.w()), 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace takeoff
