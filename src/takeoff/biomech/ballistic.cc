#include "takeoff/biomech/ballistic.h"

#include <algorithm>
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

void RobustBallisticOptions::Check() const {
  CheckOption(gravity_mps2 > 0.0, "gravity_mps2", gravity_mps2, "gravity_mps2 > 0");
  CheckOption(huber_k > 0.0, "huber_k", huber_k, "huber_k > 0");
  CheckOption(min_scale_m > 0.0, "min_scale_m", min_scale_m, "min_scale_m > 0");
  CheckOption(iterations >= 1, "iterations", iterations, "iterations >= 1");
}

BallisticFit FitBallisticRobust(const std::vector<double>& times_s,
                                const std::vector<Eigen::Vector3d>& positions_m,
                                const std::vector<double>& weights_in,
                                const RobustBallisticOptions& options,
                                std::vector<double>* weights_out) {
  options.Check();
  const int n = static_cast<int>(times_s.size());
  CheckOption(positions_m.size() == times_s.size(), "positions_m.size()",
              static_cast<double>(positions_m.size()),
              "positions_m.size() == times_s.size() = " + std::to_string(n));
  CheckOption(weights_in.size() == times_s.size(), "weights_in.size()",
              static_cast<double>(weights_in.size()),
              "weights_in.size() == times_s.size() = " + std::to_string(n));
  double sum_w = 0.0, sum_wt = 0.0;
  for (int i = 0; i < n; ++i) {
    CheckOption(weights_in[i] >= 0.0 && std::isfinite(weights_in[i]), "weights_in[i]",
                weights_in[i], "weights_in[i] >= 0");
    sum_w += weights_in[i];
    sum_wt += weights_in[i] * times_s[i];
  }
  CheckOption(sum_w > 0.0, "sum of weights", sum_w, "sum of weights > 0");
  const double g = options.gravity_mps2;
  BallisticFit fit;
  fit.gravity_mps2 = g;
  fit.num_samples = n;
  fit.reference_time_s = sum_wt / sum_w;
  std::vector<double> dt(n), y(n), w(n), residual_abs;
  residual_abs.reserve(n);
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < n; ++i) {
      dt[i] = times_s[i] - fit.reference_time_s;
      y[i] = positions_m[i][axis] + (axis == 2 ? 0.5 * g * dt[i] * dt[i] : 0.0);
      w[i] = weights_in[i];
    }
    double a = 0.0, b = 0.0, scale = options.min_scale_m;
    for (int pass = 0; pass <= options.iterations; ++pass) {
      // Weighted least squares of y = a + b dt.
      double s0 = 0, s1 = 0, s2 = 0, sy = 0, sty = 0;
      for (int i = 0; i < n; ++i) {
        s0 += w[i];
        s1 += w[i] * dt[i];
        s2 += w[i] * dt[i] * dt[i];
        sy += w[i] * y[i];
        sty += w[i] * dt[i] * y[i];
      }
      const double determinant = s0 * s2 - s1 * s1;
      CheckOption(determinant > 1e-12 * s0 * s0, "spread of weighted sample times", determinant,
                  "samples at 2 or more distinct times with positive weight");
      a = (s2 * sy - s1 * sty) / determinant;
      b = (s0 * sty - s1 * sy) / determinant;
      if (pass == options.iterations) break;
      // Huber weights from the robust scale of the residuals.
      residual_abs.clear();
      for (int i = 0; i < n; ++i) {
        if (weights_in[i] > 0.0) residual_abs.push_back(std::abs(y[i] - a - b * dt[i]));
      }
      const size_t mid = residual_abs.size() / 2;
      std::nth_element(residual_abs.begin(), residual_abs.begin() + mid, residual_abs.end());
      scale = std::max(1.4826 * residual_abs[mid], options.min_scale_m);
      const double threshold = options.huber_k * scale;
      for (int i = 0; i < n; ++i) {
        const double r = std::abs(y[i] - a - b * dt[i]);
        w[i] = weights_in[i] * (r <= threshold ? 1.0 : threshold / r);
      }
    }
    fit.position_m[axis] = a;
    fit.velocity_mps[axis] = b;
    fit.robust_scale_m[axis] = scale;
    if (axis == 2 && weights_out != nullptr) *weights_out = w;
  }
  double sum_squares = 0.0;
  for (int i = 0; i < n; ++i) {
    sum_squares += (positions_m[i] - fit.PositionAt(times_s[i])).squaredNorm();
  }
  fit.rms_residual_m = std::sqrt(sum_squares / n);
  return fit;
}

}  // namespace takeoff
