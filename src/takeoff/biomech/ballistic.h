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

}  // namespace takeoff
