#pragma once

// The local minimisation of the particle filter's prediction step: a few
// Levenberg-Marquardt iterations on the scorer's residuals, with forward
// difference derivatives in the steps of pose_space.h. It pulls the best
// particle into the nearest minimum of the cost, which sampling alone in 38
// dimensions reaches only slowly.

#include <Eigen/Core>

#include "takeoff/track/pose_scorer.h"

namespace takeoff::track {

// How far and how carefully to descend.
struct LocalFitOptions {
  int iterations = 6;            // Gauss-Newton steps, >= 0
  double initial_damping = 1e-3;  // Levenberg-Marquardt lambda (relative to diag(J^T J)), > 0
  double position_step = 0.004;  // finite-difference step of the root position, metres, > 0
  double angle_step = 0.01;      // finite-difference step of rotations and joints, radians, > 0
  void Check() const;            // throws InvalidOptions naming the field
};

// Buffers of the fit, allocated once (about 200 kB). Not shareable between threads.
class LocalFitWorkspace {
 public:
  LocalFitWorkspace();

 private:
  friend double LocalFit(const PoseScorer&, const FrameTarget&, const MotionPrior&,
                         const LocalFitOptions&, LocalFitWorkspace*, Pose*);
  Eigen::MatrixXd jacobian_;    // kMaxResiduals x kNumPoseDofs
  Eigen::VectorXd residuals_;   // at the current pose
  Eigen::VectorXd trial_;       // at a trial pose
};

// Moves `pose` downhill; returns its final cost (never above the initial).
double LocalFit(const PoseScorer& scorer, const FrameTarget& target, const MotionPrior& prior,
                const LocalFitOptions& options, LocalFitWorkspace* workspace, Pose* pose);

}  // namespace takeoff::track
