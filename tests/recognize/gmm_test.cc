// Mixture fitting: recovers separated clusters, deterministically.

#include "takeoff/recognize/gmm.h"

#include <gtest/gtest.h>

#include <random>

#include "takeoff/core/error.h"

namespace takeoff::recognize {
namespace {

Eigen::MatrixXd TwoClusters(int per_cluster, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd x(2, 2 * per_cluster);
  for (int i = 0; i < 2 * per_cluster; ++i) {
    const double cx = i < per_cluster ? -5.0 : 5.0;
    x(0, i) = cx + g(rng);
    x(1, i) = 2.0 + 0.5 * g(rng);
  }
  return x;
}

TEST(FitGmm, RecoversTwoSeparatedClusters) {
  GmmFitOptions options;
  options.components = 2;
  options.variance_floor = 1e-3;
  const DiagonalGmm gmm = FitGmm(TwoClusters(400, 1), options);
  ASSERT_EQ(gmm.components(), 2);
  const double lo = std::min(gmm.means(0, 0), gmm.means(0, 1));
  const double hi = std::max(gmm.means(0, 0), gmm.means(0, 1));
  EXPECT_NEAR(lo, -5.0, 0.2);
  EXPECT_NEAR(hi, 5.0, 0.2);
  EXPECT_NEAR(gmm.weights.sum(), 1.0, 1e-12);
  EXPECT_NEAR(gmm.variances(1, 0), 0.25, 0.05);
  EXPECT_GT(gmm.LogLikelihood(Eigen::Vector2d(5, 2)), gmm.LogLikelihood(Eigen::Vector2d(0, 2)) + 5);
}

TEST(FitGmm, SameDataGiveTheSameModel) {
  const Eigen::MatrixXd x = TwoClusters(200, 2);
  const DiagonalGmm a = FitGmm(x, {}), b = FitGmm(x, {});
  EXPECT_EQ(a.means, b.means);
  EXPECT_EQ(a.variances, b.variances);
  EXPECT_EQ(a.weights, b.weights);
}

TEST(FitGmm, SingleSampleGetsTheVarianceFloor) {
  GmmFitOptions options;
  options.variance_floor = 0.3;
  const DiagonalGmm gmm = FitGmm(Eigen::MatrixXd::Constant(3, 1, 1.5), options);
  EXPECT_EQ(gmm.components(), 1);
  EXPECT_EQ(gmm.variances, Eigen::MatrixXd::Constant(3, 1, 0.3));
}

// The robust score: a dimension counts at most max_sq_distance (in its
// component's variances) however far off it is; within that, the density.
TEST(DiagonalGmm, RobustScoreCapsEachDimensionsCost) {
  DiagonalGmm gmm;
  gmm.weights = Eigen::VectorXd::Ones(1);
  gmm.means = Eigen::MatrixXd::Zero(3, 1);
  gmm.variances = Eigen::MatrixXd::Constant(3, 1, 4.0);  // sigma 2
  gmm.Finalize();
  const double at_mean = gmm.LogLikelihood(Eigen::Vector3d::Zero());
  const Eigen::Vector3d near(1.0, -2.0, 0.0);             // 0.25 + 1 sigma²
  EXPECT_DOUBLE_EQ(gmm.LogLikelihood(near, 9.0), gmm.LogLikelihood(near));
  EXPECT_NEAR(gmm.LogLikelihood(near), at_mean - 0.5 * 1.25, 1e-12);
  const Eigen::Vector3d outlier(1.0, -2.0, 200.0);       // 100 sigma off in z
  EXPECT_NEAR(gmm.LogLikelihood(outlier, 9.0), at_mean - 0.5 * (1.25 + 9.0), 1e-12);
  EXPECT_NEAR(gmm.LogLikelihood(outlier), at_mean - 0.5 * (1.25 + 10000.0), 1e-9);
}

TEST(FitGmm, BadOptionsNameTheField) {
  GmmFitOptions options;
  options.components = 0;
  try {
    FitGmm(Eigen::MatrixXd::Zero(2, 5), options);
    FAIL();
  } catch (const InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("components"), std::string::npos);
  }
}

}  // namespace
}  // namespace takeoff::recognize
