#pragma once

// Joint angles for reporting (formats.md's joint_angles_deg), computed from
// the 17 keypoints alone so any tool (`takeoff eval` on truth and analysis
// files alike) gets the same numbers. Definitions in docs/body_model.md.
//
// Trunk frame from keypoints: z_t = unit(neck - pelvis); x_t = unit(r_hip -
// l_hip with its z_t part removed) (athlete's right); y_t = z_t x x_t
// (anterior).

#include <array>
#include <string_view>

#include "takeoff/body/kinematics.h"
#include "takeoff/body/skeleton.h"

namespace takeoff {

// Reported angles, in the order of kReportedAngleNames.
enum class ReportedAngle : int {
  kLeftKneeFlexion = 0,
  kRightKneeFlexion,
  kLeftHipFlexion,
  kRightHipFlexion,
  kLeftElbowFlexion,
  kRightElbowFlexion,
  kLeftShoulderFlexion,
  kRightShoulderFlexion,
  kLeftHipAbduction,
  kRightHipAbduction,
  kLeftShoulderAbduction,
  kRightShoulderAbduction,
  kTrunkInclination,
  kSplitAngle,
};
inline constexpr int kNumReportedAngles = 14;
// Keys of formats.md's joint_angles_deg, in ReportedAngle order.
inline constexpr std::array<std::string_view, kNumReportedAngles> kReportedAngleNames = {
    "l_knee_flexion",       "r_knee_flexion",       "l_hip_flexion",
    "r_hip_flexion",        "l_elbow_flexion",      "r_elbow_flexion",
    "l_shoulder_flexion",   "r_shoulder_flexion",   "l_hip_abduction",
    "r_hip_abduction",      "l_shoulder_abduction", "r_shoulder_abduction",
    "trunk_inclination",    "split_angle"};
// Angles in degrees, indexed by ReportedAngle.
using ReportedAnglesDeg = std::array<double, kNumReportedAngles>;

// All reported angles from world-frame keypoints (z up), degrees:
//   *_knee_flexion / *_elbow_flexion: 180 - inner angle at the joint (0 = straight);
//   *_hip_flexion / *_shoulder_flexion: angle of the thigh / upper arm in the
//     trunk's sagittal plane (y_t, -z_t), positive forward; hip in (-180, 180],
//     shoulder in (-90, 270];
//   *_hip_abduction / *_shoulder_abduction: elevation of the limb out of the
//     sagittal plane towards its own side, in [-90, 90];
//   trunk_inclination: angle between neck - pelvis and world +z, [0, 180];
//   split_angle: angle between the two thighs (hip -> knee), [0, 180].
ReportedAnglesDeg JointAnglesDegFromKeypoints(const Keypoints& keypoints_in_world);

// Same via KeypointsFromPose.
ReportedAnglesDeg JointAnglesDegFromPose(const Skeleton& skeleton, const Pose& pose);

}  // namespace takeoff
