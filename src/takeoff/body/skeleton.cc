#include "takeoff/body/skeleton.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "takeoff/core/error.h"
#include "takeoff/geom/rotation.h"

namespace takeoff {

PoseVector Pose::ToVector() const {
  PoseVector v;
  v.segment<3>(0) = root_position;
  v.segment<3>(3) = root_rotation;
  v.segment<kNumJointDofs>(kNumRootDofs) = joint_angles;
  return v;
}

Pose Pose::FromVector(const PoseVector& vector) {
  Pose pose;
  pose.root_position = vector.segment<3>(0);
  pose.root_rotation = vector.segment<3>(3);
  pose.joint_angles = vector.segment<kNumJointDofs>(kNumRootDofs);
  return pose;
}

void ClampToLimits(Pose* pose) {
  for (int i = 0; i < kNumJointDofs; ++i) {
    pose->joint_angles[i] = std::clamp(pose->joint_angles[i], kDofTable[i].min, kDofTable[i].max);
  }
}

bool WithinLimits(const Pose& pose, double tolerance) {
  for (int i = 0; i < kNumJointDofs; ++i) {
    const double q = pose.joint_angles[i];
    if (!(q >= kDofTable[i].min - tolerance && q <= kDofTable[i].max + tolerance)) return false;
  }
  return true;
}

Pose SampleRandomPose(std::mt19937* rng, const Eigen::Vector3d& root_position) {
  Pose pose;
  pose.root_position = root_position;
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond q(normal(*rng), normal(*rng), normal(*rng), normal(*rng));
  if (q.squaredNorm() < 1e-12) q = Eigen::Quaterniond::Identity();
  pose.root_rotation = RotationVectorFromQuaternion(q.normalized());
  for (int i = 0; i < kNumJointDofs; ++i) {
    std::uniform_real_distribution<double> uniform(kDofTable[i].min, kDofTable[i].max);
    pose.joint_angles[i] = uniform(*rng);
  }
  return pose;
}

Skeleton::Skeleton(const BodyDimensions& dimensions) : dimensions_(dimensions) {
  for (int i = 0; i < kNumDimensions; ++i) {
    const std::string name(kDimensionNames[i]);
    if (i == static_cast<int>(Dimension::kShoulderDrop)) {
      CheckOption(std::isfinite(dimensions[i]), name, dimensions[i], name + " finite");
    } else {
      CheckOption(std::isfinite(dimensions[i]) && dimensions[i] > 0, name, dimensions[i],
                  name + " > 0");
    }
  }
  auto dim = [&](Dimension d) { return dimensions_[static_cast<int>(d)]; };
  auto g = [&](Segment s) -> SegmentGeometry& { return geometry_[static_cast<int>(s)]; };
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d right = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d forward = Eigen::Vector3d::UnitY();

  // Vertical segments: spine along +z (trunk, neck, head) or -z (limbs),
  // cross-section width along x (lateral), depth along y (anterior).
  auto vertical = [&](Segment s, const Eigen::Vector3d& joint_in_parent, double length) {
    SegmentGeometry& geometry = g(s);
    geometry.joint_in_parent = joint_in_parent;
    geometry.spine_start = Eigen::Vector3d::Zero();
    geometry.spine_end = length * up;
    geometry.width_axis = right;
    geometry.depth_axis = forward;
  };
  vertical(Segment::kLowerTrunk, Eigen::Vector3d::Zero(), dim(Dimension::kLowerTrunkLength));
  vertical(Segment::kUpperTrunk, dim(Dimension::kLowerTrunkLength) * up,
           dim(Dimension::kUpperTrunkLength));
  vertical(Segment::kNeck, dim(Dimension::kUpperTrunkLength) * up, dim(Dimension::kNeckLength));
  vertical(Segment::kHead, dim(Dimension::kNeckLength) * up, dim(Dimension::kHeadLength));

  // Shoulder girdle: sternoclavicular joints 15% of the half shoulder width
  // off the midline at the base of the neck; spine to the shoulder joint.
  const double half_shoulder = 0.5 * dim(Dimension::kShoulderWidth);
  const double sternoclavicular = 0.15 * half_shoulder;
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;  // left is -x
    const Segment clavicle = side == 0 ? Segment::kLeftClavicle : Segment::kRightClavicle;
    const Segment upper_arm = side == 0 ? Segment::kLeftUpperArm : Segment::kRightUpperArm;
    const Segment forearm = side == 0 ? Segment::kLeftForearm : Segment::kRightForearm;
    const Segment hand = side == 0 ? Segment::kLeftHand : Segment::kRightHand;
    const Segment thigh = side == 0 ? Segment::kLeftThigh : Segment::kRightThigh;
    const Segment shank = side == 0 ? Segment::kLeftShank : Segment::kRightShank;
    const Segment foot = side == 0 ? Segment::kLeftFoot : Segment::kRightFoot;

    SegmentGeometry& c = g(clavicle);
    c.joint_in_parent = Eigen::Vector3d(sign * sternoclavicular, 0.0, dim(Dimension::kUpperTrunkLength));
    c.spine_start = Eigen::Vector3d::Zero();
    c.spine_end = Eigen::Vector3d(sign * (half_shoulder - sternoclavicular), 0.0,
                                  -dim(Dimension::kShoulderDrop));
    c.width_axis = up;
    c.depth_axis = forward;

    vertical(upper_arm, c.spine_end, dim(Dimension::kUpperArmLength));
    g(upper_arm).spine_end = -dim(Dimension::kUpperArmLength) * up;
    vertical(forearm, g(upper_arm).spine_end, dim(Dimension::kForearmLength));
    g(forearm).spine_end = -dim(Dimension::kForearmLength) * up;
    vertical(hand, g(forearm).spine_end, dim(Dimension::kHandLength));
    g(hand).spine_end = -dim(Dimension::kHandLength) * up;

    vertical(thigh, Eigen::Vector3d(sign * 0.5 * dim(Dimension::kHipWidth), 0.0, 0.0),
             dim(Dimension::kThighLength));
    g(thigh).spine_end = -dim(Dimension::kThighLength) * up;
    vertical(shank, g(thigh).spine_end, dim(Dimension::kShankLength));
    g(shank).spine_end = -dim(Dimension::kShankLength) * up;

    // Foot: horizontal spine half the ankle height above the sole, from the
    // heel to the toe tip; cross-section as thick as the ankle height.
    SegmentGeometry& f = g(foot);
    const double length = dim(Dimension::kFootLength);
    const double half_height = 0.5 * dim(Dimension::kAnkleHeight);
    f.joint_in_parent = g(shank).spine_end;
    f.spine_start = Eigen::Vector3d(0.0, -kHeelFractionOfFoot * length, -half_height);
    f.spine_end = Eigen::Vector3d(0.0, (1.0 - kHeelFractionOfFoot) * length, -half_height);
    f.width_axis = right;
    f.depth_axis = up;
  }
  // Make the cross-section axes exactly perpendicular to the spine (the
  // clavicle's spine slopes by the shoulder drop).
  for (SegmentGeometry& geometry : geometry_) {
    const Eigen::Vector3d spine = (geometry.spine_end - geometry.spine_start).normalized();
    geometry.width_axis = (geometry.width_axis - geometry.width_axis.dot(spine) * spine).normalized();
    geometry.depth_axis = (geometry.depth_axis - geometry.depth_axis.dot(spine) * spine -
                           geometry.depth_axis.dot(geometry.width_axis) * geometry.width_axis)
                              .normalized();
  }
}

double Skeleton::SegmentLength(Segment segment) const {
  const SegmentGeometry& g = geometry(segment);
  return (g.spine_end - g.spine_start).norm();
}

double Skeleton::Stature() const {
  return StandingPelvisHeight() + dimension(Dimension::kLowerTrunkLength) +
         dimension(Dimension::kUpperTrunkLength) + dimension(Dimension::kNeckLength) +
         dimension(Dimension::kHeadLength);
}

double Skeleton::StandingPelvisHeight() const {
  return dimension(Dimension::kAnkleHeight) + dimension(Dimension::kShankLength) +
         dimension(Dimension::kThighLength);
}

}  // namespace takeoff
