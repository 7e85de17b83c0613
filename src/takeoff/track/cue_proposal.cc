#include "takeoff/track/cue_proposal.h"

#include <algorithm>
#include <array>
#include <optional>

#include <Eigen/Dense>

#include "takeoff/core/error.h"

namespace takeoff::track {

void CueProposalOptions::Check() const {
  CheckOption(min_score >= 0 && min_score <= 1, "proposal.min_score", min_score, "must be in [0, 1]");
  CheckOption(angle_sigma_rad > 0, "proposal.angle_sigma_rad", angle_sigma_rad, "must be > 0");
  CheckOption(iterations >= 1, "proposal.iterations", iterations, "must be >= 1");
  CheckOption(min_miss_px >= 0, "proposal.min_miss_px", min_miss_px, "must be >= 0");
}

namespace {

// One limb: its four DOFs, the segments whose origins are its middle and end
// joints, and the detector's joints for them.
struct Limb {
  std::array<Dof, 4> dofs;
  Segment middle;
  Segment end;
  CueJoint middle_joint;
  CueJoint end_joint;
};

constexpr std::array<Limb, 4> kLimbs = {{
    {{Dof::kLeftHipFlexion, Dof::kLeftHipAbduction, Dof::kLeftHipRotation, Dof::kLeftKneeFlexion},
     Segment::kLeftShank, Segment::kLeftFoot, CueJoint::kLeftKnee, CueJoint::kLeftAnkle},
    {{Dof::kRightHipFlexion, Dof::kRightHipAbduction, Dof::kRightHipRotation, Dof::kRightKneeFlexion},
     Segment::kRightShank, Segment::kRightFoot, CueJoint::kRightKnee, CueJoint::kRightAnkle},
    {{Dof::kLeftShoulderFlexion, Dof::kLeftShoulderAbduction, Dof::kLeftShoulderRotation,
      Dof::kLeftElbowFlexion},
     Segment::kLeftForearm, Segment::kLeftHand, CueJoint::kLeftElbow, CueJoint::kLeftWrist},
    {{Dof::kRightShoulderFlexion, Dof::kRightShoulderAbduction, Dof::kRightShoulderRotation,
      Dof::kRightElbowFlexion},
     Segment::kRightForearm, Segment::kRightHand, CueJoint::kRightElbow, CueJoint::kRightWrist},
}};

// Where the detector puts a joint, when it is sure enough.
std::optional<Eigen::Vector2d> Detected(const KeypointEvidence& keypoints, CueJoint joint, float min_score) {
  const int j = static_cast<int>(joint);
  if (keypoints.count[j] == 0 || keypoints.candidates[j][0].score < min_score) return std::nullopt;
  return keypoints.candidates[j][0].pixel.cast<double>();
}

// The targets of one limb: middle and end joint, either may be missing.
struct Targets {
  std::optional<Eigen::Vector2d> middle;
  std::optional<Eigen::Vector2d> end;
  bool any() const { return middle || end; }
};

// Projections of a limb's middle and end joints for `pose`.
struct LimbPixels {
  std::optional<Eigen::Vector2d> middle;
  std::optional<Eigen::Vector2d> end;
};

LimbPixels Project(const Camera& camera, const SegmentPoses& world_from_segment, const Limb& limb) {
  return {camera.Project(world_from_segment[static_cast<int>(limb.middle)].translation),
          camera.Project(world_from_segment[static_cast<int>(limb.end)].translation)};
}

LimbPixels Project(const Skeleton& skeleton, const Camera& camera, const Pose& pose, const Limb& limb) {
  SegmentPoses world_from_segment;
  ForwardKinematics(skeleton, pose, &world_from_segment);
  return Project(camera, world_from_segment, limb);
}

// Largest image distance of a limb's joints to its targets (missing ones count nothing).
double WorstMiss(const LimbPixels& pixels, const Targets& targets) {
  constexpr double kUnseen = 1e6;
  double d = 0;
  if (targets.middle) d = std::max(d, pixels.middle ? (*pixels.middle - *targets.middle).norm() : kUnseen);
  if (targets.end) d = std::max(d, pixels.end ? (*pixels.end - *targets.end).norm() : kUnseen);
  return d;
}

// Squared image distance of a limb's joints to its targets (missing ones count nothing).
double Mismatch(const LimbPixels& pixels, const Targets& targets) {
  constexpr double kUnseen = 1e6;  // a joint behind the camera
  double d = 0;
  if (targets.middle) d += pixels.middle ? (*pixels.middle - *targets.middle).squaredNorm() : kUnseen;
  if (targets.end) d += pixels.end ? (*pixels.end - *targets.end).squaredNorm() : kUnseen;
  return d;
}

// Residuals of one limb: joints to targets (pixels), then angles to the start (sigmas).
using LimbResiduals = Eigen::Matrix<double, 8, 1>;

bool Residuals(const Skeleton& skeleton, const Camera& camera, const Pose& pose, const Pose& start,
               const Limb& limb, const Targets& targets, double angle_sigma, LimbResiduals* r) {
  const LimbPixels pixels = Project(skeleton, camera, pose, limb);
  r->setZero();
  if (targets.middle) {
    if (!pixels.middle) return false;
    r->segment<2>(0) = *pixels.middle - *targets.middle;
  }
  if (targets.end) {
    if (!pixels.end) return false;
    r->segment<2>(2) = *pixels.end - *targets.end;
  }
  for (int k = 0; k < 4; ++k) (*r)[4 + k] = (pose.angle(limb.dofs[k]) - start.angle(limb.dofs[k])) / angle_sigma;
  return true;
}

void Clamp(const Limb& limb, Pose* pose) {
  for (const Dof dof : limb.dofs) {
    const DofInfo& info = GetDofInfo(dof);
    pose->angle(dof) = std::clamp(pose->angle(dof), info.min, info.max);
  }
}

// Gauss-Newton on the limb's four angles; keeps the pose unchanged when no step helps.
bool Aim(const Skeleton& skeleton, const Camera& camera, const Limb& limb, const Targets& targets,
         const CueProposalOptions& options, Pose* pose) {
  const Pose start = *pose;
  LimbResiduals r;
  if (!Residuals(skeleton, camera, *pose, start, limb, targets, options.angle_sigma_rad, &r)) return false;
  double cost = r.squaredNorm();
  constexpr double kDelta = 1e-4;
  for (int it = 0; it < options.iterations; ++it) {
    Eigen::Matrix<double, 8, 4> jacobian;
    for (int k = 0; k < 4; ++k) {
      Pose moved = *pose;
      moved.angle(limb.dofs[k]) += kDelta;
      LimbResiduals rk;
      if (!Residuals(skeleton, camera, moved, start, limb, targets, options.angle_sigma_rad, &rk)) return false;
      jacobian.col(k) = (rk - r) / kDelta;
    }
    Eigen::Matrix4d normal = jacobian.transpose() * jacobian;
    normal.diagonal().array() += 1e-6;
    const Eigen::Vector4d step = normal.ldlt().solve(-jacobian.transpose() * r);
    Pose next = *pose;
    for (int k = 0; k < 4; ++k) next.angle(limb.dofs[k]) += step[k];
    Clamp(limb, &next);
    LimbResiduals rn;
    if (!Residuals(skeleton, camera, next, start, limb, targets, options.angle_sigma_rad, &rn)) break;
    const double next_cost = rn.squaredNorm();
    if (next_cost >= cost) break;
    *pose = next;
    r = rn;
    cost = next_cost;
  }
  return true;
}

}  // namespace

int AimLimbsAtCue(const Skeleton& skeleton, const Camera& camera, const KeypointEvidence& keypoints,
                  const CueProposalOptions& options, Pose* pose) {
  int moved = 0;
  for (int pair = 0; pair < 4; pair += 2) {
    const Limb& left = kLimbs[pair];
    const Limb& right = kLimbs[pair + 1];
    const Targets detected_left{Detected(keypoints, left.middle_joint, options.min_score),
                                Detected(keypoints, left.end_joint, options.min_score)};
    const Targets detected_right{Detected(keypoints, right.middle_joint, options.min_score),
                                 Detected(keypoints, right.end_joint, options.min_score)};
    if (!detected_left.any() && !detected_right.any()) continue;
    // Sides by proximity: the pose's limbs go to the detected sides they are
    // clearly nearer (half the squared distance), so a proposal keeps the
    // sides the motion had; when the pose cannot tell (its two limbs
    // together), the detector's labels.
    SegmentPoses world_from_segment;  // one pass of the kinematics for both limbs
    ForwardKinematics(skeleton, *pose, &world_from_segment);
    const LimbPixels at_left = Project(camera, world_from_segment, left);
    const LimbPixels at_right = Project(camera, world_from_segment, right);
    const double straight = Mismatch(at_left, detected_left) + Mismatch(at_right, detected_right);
    const double crossed = Mismatch(at_left, detected_right) + Mismatch(at_right, detected_left);
    const bool swap = crossed + options.min_miss_px * options.min_miss_px < 0.5 * straight;
    const Targets& for_left = swap ? detected_right : detected_left;
    const Targets& for_right = swap ? detected_left : detected_right;
    if (for_left.any() && WorstMiss(at_left, for_left) > options.min_miss_px &&
        Aim(skeleton, camera, left, for_left, options, pose)) {
      ++moved;
    }
    if (for_right.any() && WorstMiss(at_right, for_right) > options.min_miss_px &&
        Aim(skeleton, camera, right, for_right, options, pose)) {
      ++moved;
    }
  }
  return moved;
}

}  // namespace takeoff::track
