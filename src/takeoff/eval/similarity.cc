#include "takeoff/eval/similarity.h"

#include <Eigen/SVD>

#include "takeoff/core/check.h"

namespace takeoff::eval {

Similarity3d AlignSimilarity(const std::vector<Eigen::Vector3d>& source,
                             const std::vector<Eigen::Vector3d>& target) {
  TAKEOFF_CHECK(source.size() == target.size());
  TAKEOFF_CHECK(!source.empty());
  const double n = static_cast<double>(source.size());
  Eigen::Vector3d source_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < source.size(); ++i) {
    source_mean += source[i];
    target_mean += target[i];
  }
  source_mean /= n;
  target_mean /= n;

  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // target x source^T
  double source_variance = 0.0;
  for (size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3d a = source[i] - source_mean;
    const Eigen::Vector3d b = target[i] - target_mean;
    covariance.noalias() += b * a.transpose();
    source_variance += a.squaredNorm();
  }
  covariance /= n;
  source_variance /= n;

  Similarity3d result;
  if (source_variance < 1e-18) {
    result.translation = target_mean - source_mean;
    return result;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d sign = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) sign.z() = -1.0;
  result.rotation = svd.matrixU() * sign.asDiagonal() * svd.matrixV().transpose();
  result.scale = svd.singularValues().dot(sign) / source_variance;
  result.translation = target_mean - result.scale * (result.rotation * source_mean);
  return result;
}

}  // namespace takeoff::eval
