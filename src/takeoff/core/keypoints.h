#pragma once

// The 17 keypoints of docs/formats.md, in file order: the one definition
// that io (files), body (kinematics) and motion (biomechanics input) share.

#include <array>
#include <string_view>

namespace takeoff {

// Keypoint indices, formats.md order.
enum class Keypoint : int {
  kPelvis = 0,
  kLeftHip,
  kLeftKnee,
  kLeftAnkle,
  kLeftToe,
  kRightHip,
  kRightKnee,
  kRightAnkle,
  kRightToe,
  kNeck,
  kHead,
  kLeftShoulder,
  kLeftElbow,
  kLeftWrist,
  kRightShoulder,
  kRightElbow,
  kRightWrist,
};

// Number of keypoints per frame.
inline constexpr int kNumKeypoints = 17;

// formats.md names in Keypoint order.
inline constexpr std::array<std::string_view, kNumKeypoints> kKeypointNames = {
    "pelvis", "l_hip",   "l_knee", "l_ankle", "l_toe",      "r_hip",   "r_knee",  "r_ankle", "r_toe",
    "neck",   "head",    "l_shoulder", "l_elbow", "l_wrist", "r_shoulder", "r_elbow", "r_wrist"};

}  // namespace takeoff
