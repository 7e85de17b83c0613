#pragma once

// The motion vector of Green & Guan (2004, 2006): per frame, the joint angles
// (about 32), the root's position and orientation (6), the centre of mass (3)
// and the principal axis (2), each with its first and second time derivative.
//
// Layout of one vector (MotionVectorLayout gives the offsets):
//   [0, n)        joint angles, radians, as passed in (n may be 0)
//   [n, n+3)      root position = pelvis keypoint, metres (world)
//   [n+3, n+6)    root orientation = rotation vector of world_from_body,
//                 radians, unwrapped over time (|r| may exceed π so that a
//                 somersault is a continuous ramp, not a saw-tooth)
//   [n+6, n+9)    centre of mass, metres (world)
//   [n+9, n+11)   principal axis a as two tilt angles, radians:
//                 a = Rx(alpha) Ry(beta) e_z, i.e. alpha = atan2(-a_y, a_z)
//                 (unwrapped) and beta = asin(a_x); the chart is singular
//                 only for an axis lying along world x.
// Derivatives of each block are per second and per second².

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "takeoff/motion/body_sample.h"
#include "takeoff/motion/causal_differentiator.h"
#include "takeoff/motion/savitzky_golay.h"

namespace takeoff {

// Offsets of the blocks of a motion vector with `num_joint_angles` angles.
class MotionVectorLayout {
 public:
  // `num_joint_angles` >= 0.
  explicit MotionVectorLayout(int num_joint_angles = 0);
  // Number of joint angles n.
  int num_joint_angles() const { return num_joint_angles_; }
  // Offset of the joint angles (0).
  int JointAngles() const { return 0; }
  // Offset of the root position (3 values).
  int RootPosition() const { return num_joint_angles_; }
  // Offset of the root orientation rotation vector (3 values).
  int RootOrientation() const { return num_joint_angles_ + 3; }
  // Offset of the centre of mass (3 values).
  int Com() const { return num_joint_angles_ + 6; }
  // Offset of the principal-axis tilt angles (2 values).
  int PrincipalAxis() const { return num_joint_angles_ + 9; }
  // Length of one vector (n + 11).
  int size() const { return num_joint_angles_ + 11; }

 private:
  int num_joint_angles_;
};

// Builds the undifferentiated part of successive motion vectors; keeps the
// unwrapping state of the orientation and principal-axis angles, so feed it
// frames in order.
class MotionVectorBuilder {
 public:
  explicit MotionVectorBuilder(const MotionVectorLayout& layout);
  // Writes the vector of `sample` (joint angles from `joint_angles_rad`, of
  // layout.num_joint_angles() entries) into `out` (layout.size() entries).
  // Returns false, leaving `out` untouched and the state as it was, when the
  // sample is invalid or its orientation cannot be determined.
  bool Build(const BodySample& sample, const Eigen::Ref<const Eigen::VectorXd>& joint_angles_rad,
             Eigen::Ref<Eigen::VectorXd> out);
  // Forgets the unwrapping state.
  void Reset();

 private:
  MotionVectorLayout layout_;
  std::optional<Eigen::Vector3d> last_rotation_vector_;
  std::optional<double> last_alpha_;
};

// Motion vectors of a whole series with their derivatives (offline).
struct MotionSeries {
  MotionVectorLayout layout;
  // value/first/second: layout.size() × frames; valid: the frame has a vector.
  SignalDerivatives derivatives;
};

// Computes the motion vectors of `series` and differentiates them with a
// Savitzky–Golay filter, never across a lost frame. `series.joint_angles_rad`
// gives the joint angles (0 rows for none). Throws InvalidOptions on bad
// options or when joint_angles_rad has rows but not one column per frame.
MotionSeries ComputeMotionSeries(const BodySeries& series,
                                 const SavitzkyGolayFilter::Options& options);

// Live motion vector: one Update() per frame, causal derivatives.
// Preallocated; Update() does not allocate.
class LiveMotionVector {
 public:
  LiveMotionVector(const MotionVectorLayout& layout, const CausalDifferentiator::Options& options,
                   double fps);
  // Adds the next frame; returns whether it produced a vector.
  bool Update(const BodySample& sample, const Eigen::Ref<const Eigen::VectorXd>& joint_angles_rad);
  // The derivatives of the newest vector (see CausalDifferentiator).
  const CausalDifferentiator& differentiator() const { return differentiator_; }

 private:
  MotionVectorBuilder builder_;
  CausalDifferentiator differentiator_;
  Eigen::VectorXd scratch_;
};

}  // namespace takeoff
