#include "takeoff/body/joint_angles.h"

#include <algorithm>
#include <cmath>

namespace takeoff {
namespace {

double AngleBetweenDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // atan2 of |a x b| and a.b is accurate at 0 and 180 degrees.
  return RadToDeg(std::atan2(a.cross(b).norm(), a.dot(b)));
}

Eigen::Vector3d UnitOr(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const double n = v.norm();
  return n > 1e-12 ? Eigen::Vector3d(v / n) : fallback;
}

}  // namespace

ReportedAnglesDeg JointAnglesDegFromKeypoints(const Keypoints& keypoints_in_world) {
  auto k = [&](Keypoint keypoint) -> const Eigen::Vector3d& {
    return keypoints_in_world[static_cast<int>(keypoint)];
  };
  // Trunk frame: z_t up the trunk, x_t to the athlete's right, y_t forward.
  const Eigen::Vector3d z_t = UnitOr(k(Keypoint::kNeck) - k(Keypoint::kPelvis), Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d across = k(Keypoint::kRightHip) - k(Keypoint::kLeftHip);
  const Eigen::Vector3d x_t = UnitOr(across - across.dot(z_t) * z_t, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d y_t = z_t.cross(x_t);

  ReportedAnglesDeg out{};
  auto set = [&](ReportedAngle angle, double value) { out[static_cast<int>(angle)] = value; };
  // Flexion in the sagittal plane (y_t, -z_t), positive forward.
  auto sagittal_deg = [&](const Eigen::Vector3d& limb) {
    return RadToDeg(std::atan2(limb.dot(y_t), -limb.dot(z_t)));
  };
  // Elevation out of the sagittal plane towards `side` (+1 right, -1 left).
  auto abduction_deg = [&](const Eigen::Vector3d& limb, double side) {
    const Eigen::Vector3d u = UnitOr(limb, -z_t);
    return RadToDeg(std::asin(std::clamp(side * u.dot(x_t), -1.0, 1.0)));
  };

  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    const double lateral = left ? -1.0 : 1.0;
    const Eigen::Vector3d& hip = k(left ? Keypoint::kLeftHip : Keypoint::kRightHip);
    const Eigen::Vector3d& knee = k(left ? Keypoint::kLeftKnee : Keypoint::kRightKnee);
    const Eigen::Vector3d& ankle = k(left ? Keypoint::kLeftAnkle : Keypoint::kRightAnkle);
    const Eigen::Vector3d& shoulder = k(left ? Keypoint::kLeftShoulder : Keypoint::kRightShoulder);
    const Eigen::Vector3d& elbow = k(left ? Keypoint::kLeftElbow : Keypoint::kRightElbow);
    const Eigen::Vector3d& wrist = k(left ? Keypoint::kLeftWrist : Keypoint::kRightWrist);
    const Eigen::Vector3d thigh = knee - hip;
    const Eigen::Vector3d upper_arm = elbow - shoulder;
    set(left ? ReportedAngle::kLeftKneeFlexion : ReportedAngle::kRightKneeFlexion,
        AngleBetweenDeg(thigh, ankle - knee));
    set(left ? ReportedAngle::kLeftElbowFlexion : ReportedAngle::kRightElbowFlexion,
        AngleBetweenDeg(upper_arm, wrist - elbow));
    set(left ? ReportedAngle::kLeftHipFlexion : ReportedAngle::kRightHipFlexion,
        sagittal_deg(thigh));
    double shoulder_flexion = sagittal_deg(upper_arm);
    if (shoulder_flexion <= -90.0) shoulder_flexion += 360.0;
    set(left ? ReportedAngle::kLeftShoulderFlexion : ReportedAngle::kRightShoulderFlexion,
        shoulder_flexion);
    set(left ? ReportedAngle::kLeftHipAbduction : ReportedAngle::kRightHipAbduction,
        abduction_deg(thigh, lateral));
    set(left ? ReportedAngle::kLeftShoulderAbduction : ReportedAngle::kRightShoulderAbduction,
        abduction_deg(upper_arm, lateral));
  }
  set(ReportedAngle::kTrunkInclination,
      AngleBetweenDeg(k(Keypoint::kNeck) - k(Keypoint::kPelvis), Eigen::Vector3d::UnitZ()));
  set(ReportedAngle::kSplitAngle,
      AngleBetweenDeg(k(Keypoint::kLeftKnee) - k(Keypoint::kLeftHip),
                      k(Keypoint::kRightKnee) - k(Keypoint::kRightHip)));
  return out;
}

ReportedAnglesDeg JointAnglesDegFromPose(const Skeleton& skeleton, const Pose& pose) {
  return JointAnglesDegFromKeypoints(KeypointsFromPose(skeleton, pose));
}

}  // namespace takeoff
