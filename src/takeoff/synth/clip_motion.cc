#include "takeoff/synth/clip_motion.h"

#include <algorithm>
#include <cmath>

#include "takeoff/body/joint_angles.h"
#include "takeoff/geom/rotation.h"

namespace takeoff::synth {

Eigen::Vector2d IntegratedRotation(const ClipMotion& motion, double t0, double t1) {
  // Reference: fixed in space at t0, z up, x the pelvis's lateral (right)
  // axis made horizontal. reference_from_pelvis = Rx(somersault) Ry(tilt)
  // Rz(twist) (Yeadon's decomposition); somersault and twist are unwrapped.
  const Eigen::Matrix3d world_from_pelvis0 =
      QuaternionFromRotationVector(motion.PoseAt(t0).root_rotation).toRotationMatrix();
  Eigen::Vector3d right = world_from_pelvis0.col(0);
  right.z() = 0;
  if (right.norm() < 1e-6) right = Eigen::Vector3d::UnitX();
  right.normalize();
  Eigen::Matrix3d world_from_reference;
  world_from_reference << right, Eigen::Vector3d::UnitZ().cross(right), Eigen::Vector3d::UnitZ();
  constexpr double kStep = 0.001;
  Eigen::Vector2d total = Eigen::Vector2d::Zero();
  Eigen::Vector2d previous = Eigen::Vector2d::Zero();
  bool first = true;
  for (double t = t0;; t += kStep) {
    const double at = std::min(t, t1);
    const Eigen::Matrix3d reference_from_pelvis =
        world_from_reference.transpose() *
        QuaternionFromRotationVector(motion.PoseAt(at).root_rotation).toRotationMatrix();
    const Eigen::Vector3d angles = EulerFromRotation({Axis::kX, Axis::kY, Axis::kZ}, reference_from_pelvis);
    const Eigen::Vector2d current(angles[0], angles[2]);
    if (!first) {
      for (int i = 0; i < 2; ++i) total[i] += std::remainder(current[i] - previous[i], 2 * M_PI);
    }
    previous = current;
    first = false;
    if (at >= t1) break;
  }
  return total;
}

double MaxSplitDeg(const ClipMotion& motion, const Skeleton& skeleton, double t0, double t1) {
  double max_split = 0;
  for (double t = t0; t <= t1; t += 0.002) {
    const Keypoints k = KeypointsFromPose(skeleton, motion.PoseAt(t));
    max_split = std::max(
        max_split, JointAnglesDegFromKeypoints(k)[static_cast<int>(ReportedAngle::kSplitAngle)]);
  }
  return max_split;
}

std::vector<io::WhatIfRecord> SameSpeedWhatIf(double speed, double h0, double h1) {
  std::vector<io::WhatIfRecord> rows;
  for (int angle_deg = 0; angle_deg <= 90; angle_deg += 5) {
    const double a = DegToRad(angle_deg);
    const double vz = speed * std::sin(a);
    const double disc = vz * vz + 2 * kGravity * (h0 - h1);
    if (disc < 0) continue;
    const double t = (vz + std::sqrt(disc)) / kGravity;
    rows.push_back({static_cast<double>(angle_deg), vz * vz / (2 * kGravity),
                    speed * std::cos(a) * t, t, std::nullopt});
  }
  return rows;
}

AuthoredMotion::AuthoredMotion(const SkillParameters& parameters, const Skeleton& skeleton,
                               const MassModel& masses)
    : skeleton_(skeleton), motion_(parameters, skeleton, masses) {}

std::vector<io::JumpRecord> AuthoredMotion::TruthJumps(double fps, int frames) const {
  const JumpEvents& e = motion_.events();
  io::JumpRecord jump;
  jump.skill = motion_.parameters().skill;
  jump.skill_confidence = 1.0;
  jump.start_frame = static_cast<int64_t>(std::llround(e.start_time * fps));
  jump.takeoff_frame = static_cast<int64_t>(std::ceil(e.takeoff_time * fps)) - 1;
  jump.landing_frame = static_cast<int64_t>(std::ceil(e.landing_time * fps));
  jump.end_frame = std::min<int64_t>(frames - 1, std::llround(e.end_time * fps));
  jump.takeoff_time_s = e.takeoff_time;
  jump.landing_time_s = e.landing_time;
  const double flight = e.landing_time - e.takeoff_time;
  jump.flight_time_s = flight;
  const Eigen::Vector3d& v = e.takeoff_velocity;
  const double horizontal = v.head<2>().norm();
  jump.takeoff_velocity_mps = v;
  jump.takeoff_speed_mps = v.norm();
  jump.takeoff_angle_deg = RadToDeg(std::atan2(v.z(), horizontal));
  jump.height_m = v.z() * v.z() / (2 * kGravity);
  jump.height_from_flight_time_m = kGravity * flight * flight / 8;
  // Peak and distance of the actual COM (a flic-flac's flight is two arcs).
  double peak = e.takeoff_com.z() + jump.height_m;
  if (e.hands_down_time > 0) {
    for (double t = e.takeoff_time; t < e.landing_time; t += 0.001) peak = std::max(peak, motion_.ComAt(t).z());
  }
  jump.com_peak_height_m = peak;
  jump.distance_m = (motion_.ComAt(e.landing_time) - e.takeoff_com).head<2>().norm();
  const Eigen::Vector2d rotation = IntegratedRotation(*this, e.takeoff_time, e.landing_time);
  jump.somersault_deg = RadToDeg(rotation[0]);
  jump.twist_deg = RadToDeg(rotation[1]);
  jump.max_split_deg = MaxSplitDeg(*this, skeleton_, e.takeoff_time, e.landing_time);
  const Keypoints at_takeoff = KeypointsFromPose(skeleton_, motion_.PoseAt(e.takeoff_time - 1e-6));
  jump.base_of_support_at_takeoff_m = (at_takeoff[static_cast<int>(Keypoint::kLeftAnkle)] -
                                       at_takeoff[static_cast<int>(Keypoint::kRightAnkle)])
                                          .head<2>()
                                          .norm();
  jump.what_if = SameSpeedWhatIf(v.norm(), e.takeoff_com.z(), motion_.ComAt(e.landing_time).z());
  return {jump};
}

}  // namespace takeoff::synth
