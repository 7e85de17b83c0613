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

// Index of the first root-rotation entry of a PoseVector.
inline constexpr int kRootRotationIndex = 3;
// Index of the first joint-angle entry of a PoseVector.
inline constexpr int kJointIndex = kNumRootDofs;

}  // namespace takeoff::track
