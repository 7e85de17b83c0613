#include "takeoff/geom/rotation.h"

#include <algorithm>
#include <cmath>

#include "takeoff/core/check.h"

namespace takeoff {
namespace {
// Below this squared angle the closed forms lose precision; use Taylor series.
constexpr double kSmallAngleSquared = 1e-10;
}  // namespace

Eigen::Vector3d AxisVector(Axis axis) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  v[static_cast<int>(axis)] = 1.0;
  return v;
}

Eigen::Quaterniond AxisRotation(Axis axis, double angle) {
  const double half = 0.5 * angle;
  const double s = std::sin(half);
  Eigen::Quaterniond q(std::cos(half), 0.0, 0.0, 0.0);
  q.vec()[static_cast<int>(axis)] = s;
  return q;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Quaterniond QuaternionFromRotationVector(const Eigen::Vector3d& rotation_vector) {
  const double theta_sq = rotation_vector.squaredNorm();
  if (theta_sq < kSmallAngleSquared) {
    // cos(t/2) ~ 1 - t^2/8, sin(t/2)/t ~ 1/2 - t^2/48.
    const Eigen::Vector3d v = rotation_vector * (0.5 - theta_sq / 48.0);
    return Eigen::Quaterniond(1.0 - theta_sq / 8.0, v.x(), v.y(), v.z()).normalized();
  }
  const double theta = std::sqrt(theta_sq);
  const double half = 0.5 * theta;
  const Eigen::Vector3d v = rotation_vector * (std::sin(half) / theta);
  return Eigen::Quaterniond(std::cos(half), v.x(), v.y(), v.z());
}

Eigen::Vector3d RotationVectorFromQuaternion(const Eigen::Quaterniond& rotation) {
  // q and -q are the same rotation; take w >= 0 so the angle is in [0, pi].
  const double sign = rotation.w() < 0.0 ? -1.0 : 1.0;
  const double w = sign * rotation.w();
  const Eigen::Vector3d v = sign * rotation.vec();
  const double n_sq = v.squaredNorm();
  if (n_sq < kSmallAngleSquared) {
    // angle / sin(angle/2) ~ (2 / w) (1 - n^2 / (3 w^2)).
    return v * (2.0 / w) * (1.0 - n_sq / (3.0 * w * w));
  }
  const double n = std::sqrt(n_sq);
  return v * (2.0 * std::atan2(n, w) / n);
}

Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& rotation_vector) {
  const double theta_sq = rotation_vector.squaredNorm();
  const Eigen::Matrix3d k = Skew(rotation_vector);
  if (theta_sq < kSmallAngleSquared) {
    return Eigen::Matrix3d::Identity() + 0.5 * k + (1.0 / 6.0) * k * k;
  }
  const double theta = std::sqrt(theta_sq);
  const double a = (1.0 - std::cos(theta)) / theta_sq;
  const double b = (theta - std::sin(theta)) / (theta_sq * theta);
  return Eigen::Matrix3d::Identity() + a * k + b * k * k;
}

Eigen::Quaterniond RotationFromEuler(const std::array<Axis, 3>& axes,
                                     const Eigen::Vector3d& angles) {
  return AxisRotation(axes[0], angles[0]) * AxisRotation(axes[1], angles[1]) *
         AxisRotation(axes[2], angles[2]);
}

Eigen::Vector3d EulerFromRotation(const std::array<Axis, 3>& axes,
                                  const Eigen::Matrix3d& rotation) {
  const int i = static_cast<int>(axes[0]);
  const int j = static_cast<int>(axes[1]);
  const int k = static_cast<int>(axes[2]);
  TAKEOFF_CHECK(i != j && j != k && i != k);
  // +1 for cyclic sequences (xyz, yzx, zxy), -1 for the others.
  const double e = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  // atan2 keeps b accurate near +-pi/2, where asin loses half the digits.
  const double sin_b = e * rotation(i, k);
  const double cos_b = std::hypot(rotation(i, i), rotation(i, j));
  const double b = std::atan2(sin_b, cos_b);
  double a = 0.0;
  double c = 0.0;
  if (cos_b > 1e-12) {
    a = std::atan2(-e * rotation(j, k), rotation(k, k));
    c = std::atan2(-e * rotation(i, j), rotation(i, i));
  } else {
    // Gimbal lock: only a + c (or a - c) is defined; put it all into a.
    const Eigen::Matrix3d m =
        rotation * AxisRotation(axes[1], b).toRotationMatrix().transpose();
    const int i1 = (i + 1) % 3;
    const int i2 = (i + 2) % 3;
    a = std::atan2(m(i2, i1), m(i1, i1));
  }
  return Eigen::Vector3d(a, b, c);
}

}  // namespace takeoff
