#include "takeoff/biomech/ballistic.h"

#include <cmath>
#include <string>

#include "takeoff/core/error.h"

namespace takeoff {

Eigen::Vector3d BallisticFit::PositionAt(double time_s) const {
  const double dt = time_s - reference_time_s;
  Eigen::Vector3d p = position_m + velocity_mps * dt;
  p.z() -= 0.5 * gravity_mps2 * dt * dt;
  return p;
}

Eigen::Vector3d BallisticFit::VelocityAt(double time_s) const {
  Eigen::Vector3d v = velocity_mps;
  v.z() -= gravity_mps2 * (time_s - reference_time_s);
  return v;
}

double BallisticFit::ApexTime() const { return reference_time_s + velocity_mps.z() / gravity_mps2; }

double BallisticFit::ApexHeight() const {
  return position_m.z() + velocity_mps.z() * velocity_mps.z() / (2.0 * gravity_mps2);
}

std::optional<double> BallisticFit::TimeAtHeight(double z_m, bool rising) const {
  // z_r + v dt - g dt²/2 = z  ⇔  dt = (v ∓ sqrt(v² - 2 g (z - z_r))) / g
  const double v = velocity_mps.z();
  const double discriminant = v * v - 2.0 * gravity_mps2 * (z_m - position_m.z());
  if (discriminant < 0.0) return std::nullopt;
  const double root = std::sqrt(discriminant);
  return reference_time_s + (rising ? v - root : v + root) / gravity_mps2;
}

BallisticFit FitBallistic(const std::vector<double>& times_s,
                          const std::vector<Eigen::Vector3d>& positions_m, double gravity_mps2) {
  CheckOption(gravity_mps2 > 0.0, "gravity_mps2", gravity_mps2, "gravity_mps2 > 0");
  CheckOption(times_s.size() == positions_m.size(), "times_s.size()",
              static_cast<double>(times_s.size()),
              "times_s.size() == positions_m.size() = " + std::to_string(positions_m.size()));
  const int n = static_cast<int>(times_s.size());
  CheckOption(n >= 2, "number of samples", n, "number of samples >= 2");
  BallisticFit fit;
  fit.gravity_mps2 = gravity_mps2;
  fit.num_samples = n;
  double mean_t = 0.0;
  for (const double t : times_s) mean_t += t;
  mean_t /= n;
  fit.reference_time_s = mean_t;
  // With centred times the normal equations of y = a + b dt decouple:
  // a = mean(y), b = Σ dt y / Σ dt². For z, y = z + g dt²/2.
  double sum_dt2 = 0.0;
  Eigen::Vector3d mean_y = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_dty = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double dt = times_s[i] - mean_t;
    Eigen::Vector3d y = positions_m[i];
    y.z() += 0.5 * gravity_mps2 * dt * dt;
    mean_y += y;
    sum_dty += dt * y;
    sum_dt2 += dt * dt;
  }
  CheckOption(sum_dt2 > 0.0, "spread of sample times", sum_dt2, "samples at distinct times");
  fit.position_m = mean_y / n;
  fit.velocity_mps = sum_dty / sum_dt2;
  double sum_squares = 0.0;
  for (int i = 0; i < n; ++i)
    sum_squares += (positions_m[i] - fit.PositionAt(times_s[i])).squaredNorm();
  fit.rms_residual_m = std::sqrt(sum_squares / n);
  return fit;
}

}  // namespace takeoff
