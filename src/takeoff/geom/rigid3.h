#pragma once

// Rigid3d: a rigid transform of a unit quaternion and a translation.
//
// Names carry their frames and composition reads right to left:
//   const Rigid3d cam_from_pelvis = cam_from_world * world_from_pelvis;
//   const Eigen::Vector3d knee_in_cam = cam_from_pelvis * knee_in_pelvis;
// Fixed-size, no heap: safe in the tracker's hot loops.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace takeoff {

// a_from_b maps a point in frame b to frame a: p_a = rotation * p_b + translation.
// Invariant: `rotation` is a unit quaternion.
struct Rigid3d {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  // The identity transform.
  Rigid3d() = default;
  // From a unit quaternion and a translation.
  Rigid3d(const Eigen::Quaterniond& rotation_in, const Eigen::Vector3d& translation_in)
      : rotation(rotation_in), translation(translation_in) {}

  // The identity transform.
  static Rigid3d Identity() { return Rigid3d(); }

  // b_from_a for this a_from_b.
  Rigid3d Inverse() const {
    const Eigen::Quaterniond inverse_rotation = rotation.conjugate();
    return Rigid3d(inverse_rotation, -(inverse_rotation * translation));
  }

  // The 3x4 matrix [R | t].
  Eigen::Matrix<double, 3, 4> ToMatrix() const {
    Eigen::Matrix<double, 3, 4> matrix;
    matrix.leftCols<3>() = rotation.toRotationMatrix();
    matrix.col(3) = translation;
    return matrix;
  }
};

// a_from_c = a_from_b * b_from_c.
inline Rigid3d operator*(const Rigid3d& a_from_b, const Rigid3d& b_from_c) {
  return Rigid3d(a_from_b.rotation * b_from_c.rotation,
                 a_from_b.rotation * b_from_c.translation + a_from_b.translation);
}

// point_in_a = a_from_b * point_in_b.
inline Eigen::Vector3d operator*(const Rigid3d& a_from_b, const Eigen::Vector3d& point_in_b) {
  return a_from_b.rotation * point_in_b + a_from_b.translation;
}

}  // namespace takeoff
