#include "takeoff/eval/flexion_angles.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace takeoff::eval {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

enum Kp : int {
  kPelvis = 0, kLHip, kLKnee, kLAnkle, kLToe, kRHip, kRKnee, kRAnkle, kRToe,
  kNeck, kHead, kLShoulder, kLElbow, kLWrist, kRShoulder, kRElbow, kRWrist
};

Eigen::Vector3d SafeUnit(const Eigen::Vector3d& v) {
  const double norm = v.norm();
  return norm > 1e-12 ? Eigen::Vector3d(v / norm) : Eigen::Vector3d::Zero();
}

// 180 - the inner angle at `joint` between `proximal` and `distal`, degrees.
double FlexionAtJoint(const Eigen::Vector3d& proximal, const Eigen::Vector3d& joint,
                      const Eigen::Vector3d& distal) {
  const Eigen::Vector3d a = proximal - joint;
  const Eigen::Vector3d b = distal - joint;
  if (a.norm() < 1e-12 || b.norm() < 1e-12) return 0.0;
  const double inner = std::atan2(a.cross(b).norm(), a.dot(b));
  return 180.0 - inner * kDegPerRad;
}

// Angle of `limb` in the sagittal plane from -z_t towards +y_t, in (-180, 180].
double SagittalAngleDeg(const Eigen::Vector3d& limb, const Eigen::Vector3d& y_t,
                        const Eigen::Vector3d& z_t) {
  const double forward = limb.dot(y_t);
  const double down = -limb.dot(z_t);
  if (std::abs(forward) < 1e-12 && std::abs(down) < 1e-12) return 0.0;
  return std::atan2(forward, down) * kDegPerRad;
}

}  // namespace

FlexionAnglesDeg FlexionAnglesFromKeypoints(const io::Keypoints3d& k) {
  const Eigen::Vector3d z_t = SafeUnit(k[kNeck] - k[kPelvis]);
  const Eigen::Vector3d across = k[kRHip] - k[kLHip];
  const Eigen::Vector3d x_t = SafeUnit(across - across.dot(z_t) * z_t);
  const Eigen::Vector3d y_t = z_t.cross(x_t);

  FlexionAnglesDeg angles{};
  const int hips[2] = {kLHip, kRHip};
  const int knees[2] = {kLKnee, kRKnee};
  const int ankles[2] = {kLAnkle, kRAnkle};
  const int shoulders[2] = {kLShoulder, kRShoulder};
  const int elbows[2] = {kLElbow, kRElbow};
  const int wrists[2] = {kLWrist, kRWrist};
  for (int side = 0; side < 2; ++side) {
    angles[static_cast<int>(AngleFamily::kKnee)][side] =
        FlexionAtJoint(k[hips[side]], k[knees[side]], k[ankles[side]]);
    angles[static_cast<int>(AngleFamily::kElbow)][side] =
        FlexionAtJoint(k[shoulders[side]], k[elbows[side]], k[wrists[side]]);
    angles[static_cast<int>(AngleFamily::kHip)][side] =
        SagittalAngleDeg(k[knees[side]] - k[hips[side]], y_t, z_t);
    double shoulder = SagittalAngleDeg(k[elbows[side]] - k[shoulders[side]], y_t, z_t);
    if (shoulder <= -90.0) shoulder += 360.0;
    angles[static_cast<int>(AngleFamily::kShoulder)][side] = shoulder;
  }
  return angles;
}

double AngleDifferenceDeg(double a_deg, double b_deg) {
  double d = std::fmod(a_deg - b_deg, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d < -180.0) d += 360.0;
  return d;
}

}  // namespace takeoff::eval
