#pragma once

// Rotation helpers: rotation vectors (axis * angle) with Taylor branches near
// zero, the SO(3) left Jacobian, and Tait-Bryan (three distinct axes) Euler
// sequences as the joints use them. Angles in radians.

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace takeoff {

// A coordinate axis of a right-handed frame.
enum class Axis : int { kX = 0, kY = 1, kZ = 2 };

// Unit vector of `axis`.
Eigen::Vector3d AxisVector(Axis axis);

// Rotation by `angle` about `axis` (right-handed).
Eigen::Quaterniond AxisRotation(Axis axis, double angle);

// Matrix [v]x such that [v]x * w = v.cross(w).
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

// Exp: unit quaternion of the rotation vector (axis * angle); exact near zero.
Eigen::Quaterniond QuaternionFromRotationVector(const Eigen::Vector3d& rotation_vector);

// Log: rotation vector with angle in [0, pi] of a unit quaternion; exact near zero.
Eigen::Vector3d RotationVectorFromQuaternion(const Eigen::Quaterniond& rotation);

// Left Jacobian J of SO(3): Exp(w + d) ~= Exp(J(w) d) * Exp(w) for small d.
// So d(Exp(w) p)/dw = -[Exp(w) p]x * J(w).
Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& rotation_vector);

// R = R_axes[0](angles[0]) * R_axes[1](angles[1]) * R_axes[2](angles[2])
// (intrinsic sequence: each rotation about the axis already moved by the ones
// before it). The three axes must be distinct (Tait-Bryan).
Eigen::Quaterniond RotationFromEuler(const std::array<Axis, 3>& axes,
                                     const Eigen::Vector3d& angles);

// Inverse of RotationFromEuler: angles[1] in [-pi/2, pi/2], the others in
// (-pi, pi]. At gimbal lock (|angles[1]| = pi/2) angles[2] is set to 0.
Eigen::Vector3d EulerFromRotation(const std::array<Axis, 3>& axes,
                                  const Eigen::Matrix3d& rotation);

}  // namespace takeoff
