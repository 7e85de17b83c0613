#pragma once

// The 3D body data, one sample per frame, that motion/ and biomech/ work
// from. It is deliberately small and free of the tracker's and the file
// readers' types so that truth files and live tracking can both fill it.
//
// Conventions (docs/formats.md): world frame right-handed, z up, floor z = 0,
// metres and seconds. Body frame: x forward (the way the athlete faces),
// y to the athlete's left, z up the trunk (pelvis → neck); origin irrelevant.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "takeoff/core/keypoints.h"

namespace takeoff {

// One frame of 3D body data.
struct BodySample {
  double time_s = 0.0;  // frame time; frame k of a video is at k / fps
  bool valid = false;   // false for a lost frame: the fields below are then meaningless
  double confidence = 1.0;  // 0..1, the tracker's belief in this frame (1 for truth poses)
  std::array<Eigen::Vector3d, kNumKeypoints> keypoints_in_world{};  // joint centres, metres
  Eigen::Vector3d com_in_world = Eigen::Vector3d::Zero();           // whole-body COM, metres
  Eigen::Vector3d principal_axis = Eigen::Vector3d::UnitZ();        // unit, longitudinal
  // Orientation of the trunk frame (x forward, y left, z up the trunk); when
  // absent it is derived from the keypoints by WorldFromBodyFromKeypoints().
  std::optional<Eigen::Quaterniond> world_from_body;

  // The keypoint `k` in world coordinates.
  const Eigen::Vector3d& at(Keypoint k) const { return keypoints_in_world[static_cast<int>(k)]; }
};

// A time series of body samples at a constant frame rate.
struct BodySeries {
  double fps = 30.0;                // frames per second
  std::vector<BodySample> samples;  // one per frame, frame order
  // Optional joint angles for the motion vector, radians: num_angles × frames
  // (0 rows when there are none); columns of invalid frames are ignored.
  Eigen::MatrixXd joint_angles_rad;

  // Number of frames.
  int size() const { return static_cast<int>(samples.size()); }
  // Per-frame validity flags.
  std::vector<bool> ValidMask() const;
};

// Trunk frame from the keypoints: z along pelvis → neck, y along the hip line
// (right hip → left hip) made orthogonal to z, x = y × z (forward). Returns
// nullopt when the trunk or the hip line is degenerate (length < 1 mm, or
// parallel).
std::optional<Eigen::Quaterniond> WorldFromBodyFromKeypoints(const BodySample& sample);

// The sample's own orientation if it has one, else the one from its keypoints.
std::optional<Eigen::Quaterniond> WorldFromBody(const BodySample& sample);

}  // namespace takeoff
