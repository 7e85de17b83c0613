#pragma once

// Similarity (Procrustes) alignment of two point sets, after Umeyama (1991):
// the scale s, rotation R and translation t minimising
// sum_i |s R source_i + t - target_i|^2, from the SVD of the cross-covariance.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace takeoff::eval {

// target ~ scale * rotation * source + translation.
struct Similarity3d {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // proper rotation (det +1)
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  // Applies the transform to a point.
  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const {
    return scale * (rotation * point) + translation;
  }
};

// Least-squares similarity mapping `source` onto `target` (same size, >= 1
// point). Degenerate sources (all points equal) give scale 1, identity
// rotation and the centroid translation.
Similarity3d AlignSimilarity(const std::vector<Eigen::Vector3d>& source,
                             const std::vector<Eigen::Vector3d>& target);

}  // namespace takeoff::eval
