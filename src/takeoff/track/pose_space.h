#pragma once

// Steps in pose space for the tracker. A pose is [root position, root
// rotation, joint angles]; a step (a PoseVector) moves the root position by
// its first three entries, turns the root by the rotation vector of the next
// three *in the world frame* (R' = exp(step) R, so steps through an inverted
// salto never meet the rotation vector's singularity at pi) and adds the
// rest to the joint angles, which are then held inside their hard limits.

#include "takeoff/body/skeleton.h"

namespace takeoff::track {

// pose (+) step, joint angles clamped to kDofTable's limits.
Pose ApplyStep(const Pose& pose, const PoseVector& step);

// The step that takes `from` to `to`: ApplyStep(from, Difference(to, from))
// == to (up to clamping). The rotation part is the shortest one.
PoseVector Difference(const Pose& to, const Pose& from);

// The two ways to read a body reflected through a vertical plane through its
// pelvis: a camera looking along the plane's normal sees the same joint
// centres (exactly under orthography), so these are the poses a single view
// confuses with the true one.
enum class MirrorReading {
  kSwapSides,     // its left and right exchanged (a front view: facing away
                  // instead of towards the camera; a side view: the other
                  // side nearer)
  kReverseFront,  // the same sides, facing the other way (a side view:
                  // facing left instead of right); flexions change sign, so
                  // knees and elbows, which bend one way only, and the
                  // feet tell the two apart
};

// `pose` reflected through the vertical plane through its pelvis with
// horizontal unit normal `normal`, read as `reading`; joint angles clamped
// to their limits.
Pose MirroredPose(const Pose& pose, const Eigen::Vector3d& normal, MirrorReading reading);

// Index of the first root-rotation entry of a PoseVector.
inline constexpr int kRootRotationIndex = 3;
// Index of the first joint-angle entry of a PoseVector.
inline constexpr int kJointIndex = kNumRootDofs;

}  // namespace takeoff::track
