#pragma once

// Least-squares ballistic fit of a centre-of-mass trajectory in flight:
// z(t) = z_r + v_z (t - t_r) - g (t - t_r)² / 2 with g fixed, and straight
// lines in x and y. Exact physics for a body in free flight (air resistance
// neglected), so fitting all flight frames averages the measurement noise
// without biasing the result.

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace takeoff {

// Standard gravity, m/s².
inline constexpr double kStandardGravityMps2 = 9.81;

// A fitted ballistic trajectory.
struct BallisticFit {
  double reference_time_s = 0.0;                           // t_r, the mean sample time
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    // position at t_r
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // velocity at t_r
  double gravity_mps2 = kStandardGravityMps2;              // g used
  double rms_residual_m = 0.0;                             // RMS 3D distance of samples to the fit
  int num_samples = 0;                                     // samples fitted
  // Per axis, the robust standard deviation of the residuals (1.4826 ·
  // median absolute residual) of FitBallisticRobust(); zero for FitBallistic().
  Eigen::Vector3d robust_scale_m = Eigen::Vector3d::Zero();

  // Position at time t.
  Eigen::Vector3d PositionAt(double time_s) const;
  // Velocity at time t.
  Eigen::Vector3d VelocityAt(double time_s) const;
  // Time of the apex (vertical velocity zero).
  double ApexTime() const;
  // Height of the apex.
  double ApexHeight() const;
  // Time at which the trajectory is at height `z_m` on the rising branch
  // (`rising` true) or the falling branch; nullopt when z_m is above the apex.
  std::optional<double> TimeAtHeight(double z_m, bool rising) const;
};

// Fits the trajectory to `positions_m` sampled at `times_s` (same length,
// at least 2 distinct times). Throws InvalidOptions otherwise or when g <= 0.
BallisticFit FitBallistic(const std::vector<double>& times_s,
                          const std::vector<Eigen::Vector3d>& positions_m,
                          double gravity_mps2 = kStandardGravityMps2);

// Options of FitBallisticRobust().
struct RobustBallisticOptions {
  double gravity_mps2 = kStandardGravityMps2;  // g, fixed; > 0
  double huber_k = 1.345;     // Huber threshold, in robust standard deviations; > 0
  double min_scale_m = 0.002;  // floor of the robust noise scale (exact poses); > 0
  int iterations = 10;         // reweighting passes; >= 1
  void Check() const;          // throws InvalidOptions naming the field
};

// The same trajectory fitted to noisy samples with outliers (tracked
// poses): each axis on its own (x and y lines, z the parabola; a monocular
// tracker's depth noise is not its height noise) by iteratively reweighted
// least squares with Huber's loss: a sample's weight is its prior weight
// `weights_in[i]` (e.g. the tracking confidence; > 0 counts, 0 drops it)
// times min(1, k σ / |residual|), σ = 1.4826 · the median absolute residual
// of that axis over the samples of positive weight (at least `min_scale_m`). Without outliers and with
// equal weights it is FitBallistic(). `weights_out`, when given, receives
// each sample's final weight of the vertical axis (prior × Huber). Throws
// InvalidOptions on bad options, sizes that differ, negative weights, or
// fewer than 2 distinct times of positive weight.
BallisticFit FitBallisticRobust(const std::vector<double>& times_s,
                                const std::vector<Eigen::Vector3d>& positions_m,
                                const std::vector<double>& weights_in,
                                const RobustBallisticOptions& options,
                                std::vector<double>* weights_out = nullptr);

}  // namespace takeoff
