#include "takeoff/track/local_fit.h"

#include <Eigen/Cholesky>

#include "takeoff/core/error.h"
#include "takeoff/track/pose_space.h"

namespace takeoff::track {

void LocalFitOptions::Check() const {
  CheckOption(iterations >= 0, "local_fit.iterations", iterations, "must be >= 0");
  CheckOption(initial_damping > 0, "local_fit.initial_damping", initial_damping, "must be > 0");
  CheckOption(position_step > 0, "local_fit.position_step", position_step, "must be > 0");
  CheckOption(angle_step > 0, "local_fit.angle_step", angle_step, "must be > 0");
}

LocalFitWorkspace::LocalFitWorkspace()
    : jacobian_(kMaxResiduals, kNumPoseDofs), residuals_(kMaxResiduals), trial_(kMaxResiduals) {}

double LocalFit(const PoseScorer& scorer, const FrameTarget& target, const MotionPrior& prior,
                const LocalFitOptions& options, LocalFitWorkspace* workspace, Pose* pose) {
  const int m = scorer.NumResiduals(target);
  double* r = workspace->residuals_.data();
  double* trial = workspace->trial_.data();
  double cost = scorer.Residuals(*pose, target, prior, r);
  double damping = options.initial_damping;
  using Matrix = Eigen::Matrix<double, kNumPoseDofs, kNumPoseDofs>;
  using Vector = Eigen::Matrix<double, kNumPoseDofs, 1>;
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    for (int i = 0; i < kNumPoseDofs; ++i) {
      const double h = i < 3 ? options.position_step : options.angle_step;
      PoseVector step = PoseVector::Zero();
      step[i] = h;
      const Pose moved = ApplyStep(*pose, step);
      scorer.Residuals(moved, target, prior, trial);
      for (int k = 0; k < m; ++k) workspace->jacobian_(k, i) = (trial[k] - r[k]) / h;
    }
    const auto jacobian = workspace->jacobian_.topRows(m);
    const Eigen::Map<const Eigen::VectorXd> residuals(r, m);
    // Coefficient-wise products: no GEMM blocking buffers, so no allocation.
    const Matrix normal = jacobian.transpose().lazyProduct(jacobian);
    const Vector gradient = jacobian.transpose().lazyProduct(residuals);
    bool improved = false;
    for (int attempt = 0; attempt < 4 && !improved; ++attempt) {
      Matrix damped = normal;
      for (int i = 0; i < kNumPoseDofs; ++i) damped(i, i) += damping * normal(i, i) + 1e-9;
      const Vector step = -damped.ldlt().solve(gradient);
      if (!step.allFinite()) break;
      const Pose candidate = ApplyStep(*pose, step);
      const double candidate_cost = scorer.Residuals(candidate, target, prior, trial);
      if (candidate_cost < cost) {
        *pose = candidate;
        cost = candidate_cost;
        std::copy(trial, trial + m, r);
        damping = std::max(damping / 3.0, 1e-7);
        improved = true;
      } else {
        damping *= 5.0;
      }
    }
    if (!improved) break;
  }
  return cost;
}

}  // namespace takeoff::track
