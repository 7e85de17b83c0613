#pragma once

// A small synthetic truth file built in code for the eval tests: 20 frames of
// a plausible 17-keypoint skeleton (stand, crouch, take-off, flight, landing)
// seen by a pinhole camera, with one straight jump.

#include <Eigen/Core>
#include <cmath>

#include "takeoff/io/analysis_file.h"

namespace takeoff::eval::testing {

// A standing skeleton facing +y at (0, 4) on the floor, knees bent by
// `knee_bend` (0..1) and the whole body raised by `lift_m`.
inline io::Keypoints3d SkeletonAt(double lift_m, double knee_bend, double arm_swing) {
  const double z = lift_m;
  const double crouch = 0.12 * knee_bend;
  io::Keypoints3d k;
  k[0] = {0.0, 4.0, 0.95 - crouch + z};            // pelvis
  k[1] = {-0.09, 4.0, 0.95 - crouch + z};          // l_hip
  k[2] = {-0.10, 4.0 + 0.15 * knee_bend, 0.52 - 0.5 * crouch + z};  // l_knee
  k[3] = {-0.10, 4.0, 0.08 + z};                   // l_ankle
  k[4] = {-0.10, 4.18, 0.02 + z};                  // l_toe
  k[5] = {0.09, 4.0, 0.95 - crouch + z};           // r_hip
  k[6] = {0.10, 4.0 + 0.15 * knee_bend, 0.52 - 0.5 * crouch + z};   // r_knee
  k[7] = {0.10, 4.0, 0.08 + z};                    // r_ankle
  k[8] = {0.10, 4.18, 0.02 + z};                   // r_toe
  k[9] = {0.0, 4.0, 1.42 - crouch + z};            // neck
  k[10] = {0.0, 4.0, 1.58 - crouch + z};           // head
  k[11] = {-0.18, 4.0, 1.42 - crouch + z};         // l_shoulder
  k[12] = {-0.20, 4.0 + 0.25 * std::sin(arm_swing), 1.42 - 0.25 * std::cos(arm_swing) - crouch + z};
  k[13] = {-0.20, 4.0 + 0.45 * std::sin(arm_swing) + 0.05, 1.42 - 0.45 * std::cos(arm_swing) - crouch + z};
  k[14] = {0.18, 4.0, 1.42 - crouch + z};          // r_shoulder
  k[15] = {0.20, 4.0 + 0.25 * std::sin(arm_swing), 1.42 - 0.25 * std::cos(arm_swing) - crouch + z};
  k[16] = {0.20, 4.0 + 0.45 * std::sin(arm_swing) + 0.05, 1.42 - 0.45 * std::cos(arm_swing) - crouch + z};
  return k;
}

// Pinhole projection of world keypoints (camera at height 1.1 m looking along +y).
inline io::Keypoints2d Project(const io::Keypoints3d& k) {
  io::Keypoints2d uv;
  for (int i = 0; i < io::kNumKeypoints; ++i) {
    const double depth = k[i].y();
    uv[i] = {160.0 + 277.1 * k[i].x() / depth, 120.0 - 277.1 * (k[i].z() - 1.1) / depth};
  }
  return uv;
}

// The truth file: frames 0..19, one straight jump with take-off frame 10 and
// landing frame 16.
inline io::AnalysisFile MakeTruth() {
  io::AnalysisFile a;
  a.format = io::AnalysisFormat::kTruth;
  a.video = {"clip.mp4", 30.0, 320, 240, 20};
  a.camera.image_width = 320;
  a.camera.image_height = 240;
  a.camera.fx = a.camera.fy = 277.1;
  a.camera.cx = 160.0;
  a.camera.cy = 120.0;
  a.camera.pose = io::CameraPose{1.1, 0.0, 0.0};
  a.athlete = {1.65, 55.0, io::Sex::kFemale};
  for (int f = 0; f < 20; ++f) {
    io::FrameRecord r;
    r.frame = f;
    r.time_s = f / 30.0;
    r.status = io::FrameStatus::kTracked;
    r.confidence = 1.0;
    double lift = 0.0, bend = 0.0;
    io::Phase phase = io::Phase::kStand;
    if (f >= 5 && f <= 8) {
      phase = io::Phase::kCrouch;
      bend = (f - 4) / 4.0;
    } else if (f >= 9 && f <= 10) {
      phase = io::Phase::kTakeoff;
      bend = 0.5;
    } else if (f >= 11 && f <= 15) {
      phase = io::Phase::kFlight;
      lift = 0.3 * std::sin((f - 10) / 6.0 * 3.14159);
    } else if (f >= 16) {
      phase = io::Phase::kLanding;
      bend = 0.3;
    }
    const io::Keypoints3d k = SkeletonAt(lift, bend, 0.15 * f);
    r.keypoints_3d = k;
    r.keypoints_2d = Project(k);
    r.com = Eigen::Vector3d(0.0, 4.0, 0.97 - 0.12 * bend + lift);
    r.principal_axis = Eigen::Vector3d(0.0, 0.0, 1.0);
    r.phase = phase;
    a.frames.push_back(r);
  }
  io::JumpRecord j;
  j.skill = io::Skill::kStraightJump;
  j.skill_confidence = 1.0;
  j.start_frame = 5;
  j.takeoff_frame = 10;
  j.landing_frame = 16;
  j.end_frame = 19;
  j.takeoff_time_s = 0.34;
  j.landing_time_s = 0.52;
  j.flight_time_s = 0.18;
  j.takeoff_velocity_mps = {0.0, 0.1, 2.4};
  j.takeoff_speed_mps = j.takeoff_velocity_mps.norm();
  j.takeoff_angle_deg = 87.6;
  j.height_m = 0.29;
  j.height_from_flight_time_m = 9.81 * 0.18 * 0.18 / 8.0;
  j.com_peak_height_m = 1.26;
  j.distance_m = 0.02;
  j.somersault_deg = 1.0;
  j.twist_deg = -2.0;
  j.max_split_deg = 12.0;
  j.base_of_support_at_takeoff_m = 0.2;
  a.jumps.push_back(j);
  return a;
}

}  // namespace takeoff::eval::testing
