#pragma once

// Gaussian mixtures with diagonal covariances: the emission densities of
// the recognizer's HMM states. Deterministic fitting (farthest-point
// initialisation, k-means, then EM), so the same data give the same model,
// bit for bit.

#include <Eigen/Core>
#include <limits>

namespace takeoff::recognize {

// A mixture of K diagonal Gaussians in D dimensions.
struct DiagonalGmm {
  Eigen::VectorXd weights;    // K, sum to one
  Eigen::MatrixXd means;      // D × K
  Eigen::MatrixXd variances;  // D × K, > 0

  // Precomputes the per-component log normalisers; call after changing the
  // fields above (the readers and FitGmm() do).
  void Finalize();
  // log p(x); x has D entries. With `max_sq_distance` finite, a robust
  // score instead of the density: each dimension's squared distance from a
  // component's mean, in that component's standard deviations, counts at
  // most `max_sq_distance`, so one feature far off (a tracking error) costs
  // at most max_sq_distance / 2 nats instead of outweighing all the others.
  double LogLikelihood(
      const Eigen::Ref<const Eigen::VectorXd>& x,
      double max_sq_distance = std::numeric_limits<double>::infinity()) const;
  int dimension() const { return static_cast<int>(means.rows()); }
  int components() const { return static_cast<int>(means.cols()); }

 private:
  Eigen::VectorXd log_constant_;  // log weight - log normaliser, per component
  Eigen::MatrixXd inverse_variances_;
};

// Options of FitGmm().
struct GmmFitOptions {
  int components = 3;            // K; fewer when data are scarce (one per 20 samples); >= 1
  int kmeans_iterations = 10;    // >= 0
  int em_iterations = 30;        // >= 0
  double variance_floor = 0.05;  // smallest variance per dimension, data units²; > 0
  void Check() const;            // throws InvalidOptions naming the field
};

// Fits a mixture to the columns of `data` (D × N, N >= 1). Throws
// InvalidOptions on bad options and LogicError when `data` is empty.
DiagonalGmm FitGmm(const Eigen::MatrixXd& data, const GmmFitOptions& options);

}  // namespace takeoff::recognize
