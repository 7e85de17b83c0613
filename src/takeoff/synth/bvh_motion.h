#pragma once

// Real motion capture driving the synthetic athlete: a BVH file (CMU
// skeleton names) retargeted onto our skeleton.
//
// Retargeting fits our Pose to the BVH joint centres frame by frame:
// damped Gauss-Newton (Levenberg-Marquardt) on the 17 keypoints, joint
// limits enforced, a weak pull to each DOF's equilibrium for the DOFs the
// keypoints do not see (wrists), warm-started from the previous frame. The
// BVH world (Y up) becomes ours (Z up): (x, y, z)_ours = (x, -z, y)_bvh,
// turned about z by `yaw` and moved by `offset`. The root trajectory is the
// real one (not rescaled), so the athlete's stature should be the actor's:
// EstimateStature() measures it from the motion.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "takeoff/body/kinematics.h"
#include "takeoff/body/skeleton.h"
#include "takeoff/io/bvh.h"

namespace takeoff::synth {

// Which frames of a BVH file to use and how to place them.
struct BvhRetargetOptions {
  int from_frame = 1;   // first frame (CMU files start with a T-pose at frame 0)
  int to_frame = -1;    // last frame, inclusive; -1 = the last of the file
  double yaw = 0.0;     // rotation about world z applied to the motion, radians
  int iterations = 12;  // Levenberg-Marquardt iterations per frame
  void Check() const;
};

// The retargeted motion: one Pose per BVH frame.
struct RetargetedMotion {
  double frame_time_s = 0;
  std::vector<Pose> poses;
  double mean_keypoint_error_m = 0;  // fit residual over all frames and keypoints
  double max_keypoint_error_m = 0;
  // Pose at time t (t = 0 is the first retargeted frame): joint angles
  // interpolated linearly, root rotation by slerp.
  Pose PoseAt(double t) const;
  double duration() const { return frame_time_s * static_cast<double>(poses.size() - 1); }
};

// The 17 keypoints of a BVH frame in our world frame (before yaw/offset).
// Throws InputError when the file lacks a joint the mapping needs.
Keypoints BvhKeypoints(const io::BvhMotion& motion, int frame);

// Stature of the actor from the rest pose's leg length (hip joint at 0.53
// and ankle joint at 0.039 of stature), metres.
double EstimateStature(const io::BvhMotion& motion);

// `defaults` with the limb lengths, hip width and shoulder width the BVH
// rest pose measures (each kept only if within 0.5..1.6 of the default).
BodyDimensions BvhDimensions(const io::BvhMotion& motion, const BodyDimensions& defaults);

// Fits our skeleton to every frame in [from_frame, to_frame].
RetargetedMotion RetargetBvh(const io::BvhMotion& motion, const Skeleton& skeleton,
                             const BvhRetargetOptions& options);

}  // namespace takeoff::synth
