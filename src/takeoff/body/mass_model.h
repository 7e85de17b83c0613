#pragma once

// Mass model: segment masses, centres of mass and inertia tensors of an
// athlete, and the whole-body quantities the biomechanics need: centre of
// mass, inertia tensor about it, principal axes, angular momentum.

#include <array>

#include <Eigen/Core>

#include "takeoff/body/anthropometry.h"
#include "takeoff/body/kinematics.h"
#include "takeoff/body/skeleton.h"

namespace takeoff {

// Inertial parameters of one segment in its own frame.
struct SegmentMass {
  double mass = 0;                                           // kilograms
  Eigen::Vector3d com_in_segment = Eigen::Vector3d::Zero();  // metres
  Eigen::Matrix3d inertia_about_com = Eigen::Matrix3d::Zero();  // kg m^2, segment axes
};

// Principal moments (ascending) and axes (columns, world frame, right-handed).
struct PrincipalAxes {
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  // Longitudinal axis: eigenvector of the smallest moment, sign chosen to
  // point from the pelvis towards the neck (as formats.md's principal_axis).
  Eigen::Vector3d longitudinal = Eigen::Vector3d::UnitZ();
};

// Masses of an athlete on a skeleton. Immutable; cheap to copy (no heap).
class MassModel {
 public:
  // Masses from athlete.mass, fractions of SegmentInertiaTable(athlete.sex),
  // lengths from the skeleton. Calls athlete.Check().
  MassModel(const Athlete& athlete, const Skeleton& skeleton);

  // One segment's parameters.
  const SegmentMass& segment(Segment s) const { return segments_[static_cast<int>(s)]; }
  // Sum of the segment masses (= athlete mass).
  double total_mass() const { return total_mass_; }

  // Whole-body centre of mass in the world.
  Eigen::Vector3d CenterOfMass(const SegmentPoses& world_from_segment) const;
  // Inertia tensor about the whole-body COM, world axes (parallel-axis theorem).
  Eigen::Matrix3d InertiaAboutCom(const SegmentPoses& world_from_segment) const;
  // Principal axes of InertiaAboutCom; `world_from_segment` orients the
  // longitudinal axis sign.
  PrincipalAxes ComputePrincipalAxes(const SegmentPoses& world_from_segment) const;

  // Angular momentum about the whole-body COM, kg m^2/s, from each segment's
  // COM velocity and angular velocity (world frame).
  Eigen::Vector3d AngularMomentum(const SegmentPoses& world_from_segment,
                                  const std::array<Eigen::Vector3d, kNumSegments>& com_velocity,
                                  const std::array<Eigen::Vector3d, kNumSegments>& angular_velocity) const;
  // Same at the midpoint of two poses `dt` seconds apart (central differences).
  Eigen::Vector3d AngularMomentum(const SegmentPoses& world_from_segment_t0,
                                  const SegmentPoses& world_from_segment_t1, double dt) const;

 private:
  std::array<SegmentMass, kNumSegments> segments_;
  double total_mass_ = 0;
};

// Principal axes of a symmetric 3x3 inertia tensor (moments ascending).
PrincipalAxes PrincipalAxesOf(const Eigen::Matrix3d& inertia);

}  // namespace takeoff
