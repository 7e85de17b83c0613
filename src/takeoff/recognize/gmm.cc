#include "takeoff/recognize/gmm.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"

namespace takeoff::recognize {
namespace {

double LogSumExp(const Eigen::Ref<const Eigen::VectorXd>& v) {
  const double m = v.maxCoeff();
  if (!std::isfinite(m)) return m;
  return m + std::log((v.array() - m).exp().sum());
}

}  // namespace

void DiagonalGmm::Finalize() {
  TAKEOFF_CHECK(weights.size() == means.cols() && variances.rows() == means.rows() &&
                variances.cols() == means.cols() && means.cols() > 0);
  const int k = components();
  log_constant_.resize(k);
  inverse_variances_ = variances.cwiseInverse();
  for (int c = 0; c < k; ++c) {
    log_constant_(c) =
        std::log(std::max(weights(c), 1e-300)) -
        0.5 * (dimension() * std::log(2.0 * M_PI) + variances.col(c).array().log().sum());
  }
}

double DiagonalGmm::LogLikelihood(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  double max_sq_distance) const {
  TAKEOFF_DCHECK(log_constant_.size() == components());
  const int k = components();
  double best = -std::numeric_limits<double>::infinity();
  double terms[16];
  double* t = k <= 16 ? terms : nullptr;
  std::vector<double> heap;
  if (!t) {
    heap.resize(k);
    t = heap.data();
  }
  for (int c = 0; c < k; ++c) {
    const double m =
        std::isfinite(max_sq_distance)
            ? (x - means.col(c))
                  .cwiseAbs2()
                  .cwiseProduct(inverse_variances_.col(c))
                  .cwiseMin(max_sq_distance)
                  .sum()
            : (x - means.col(c)).cwiseAbs2().dot(inverse_variances_.col(c));
    t[c] = log_constant_(c) - 0.5 * m;
    best = std::max(best, t[c]);
  }
  double sum = 0.0;
  for (int c = 0; c < k; ++c) sum += std::exp(t[c] - best);
  return best + std::log(sum);
}

void GmmFitOptions::Check() const {
  CheckOption(components >= 1, "components", components, "components >= 1");
  CheckOption(kmeans_iterations >= 0, "kmeans_iterations", kmeans_iterations,
              "kmeans_iterations >= 0");
  CheckOption(em_iterations >= 0, "em_iterations", em_iterations, "em_iterations >= 0");
  CheckOption(variance_floor > 0.0, "variance_floor", variance_floor, "variance_floor > 0");
}

DiagonalGmm FitGmm(const Eigen::MatrixXd& data, const GmmFitOptions& options) {
  options.Check();
  if (data.cols() == 0) throw LogicError("FitGmm: no data");
  const int d = static_cast<int>(data.rows());
  const int n = static_cast<int>(data.cols());
  const int k = std::max(1, std::min(options.components, n / 20));

  // Farthest-point initialisation from the sample nearest the mean.
  const Eigen::VectorXd mean = data.rowwise().mean();
  Eigen::MatrixXd centres(d, k);
  Eigen::VectorXd nearest(n);
  int first = 0;
  (data.colwise() - mean).colwise().squaredNorm().minCoeff(&first);
  centres.col(0) = data.col(first);
  nearest = (data.colwise() - centres.col(0)).colwise().squaredNorm().transpose();
  for (int c = 1; c < k; ++c) {
    int far = 0;
    nearest.maxCoeff(&far);
    centres.col(c) = data.col(far);
    nearest =
        nearest.cwiseMin((data.colwise() - centres.col(c)).colwise().squaredNorm().transpose());
  }

  // k-means.
  std::vector<int> label(n, 0);
  for (int it = 0; it < options.kmeans_iterations && k > 1; ++it) {
    for (int i = 0; i < n; ++i) {
      (centres.colwise() - data.col(i)).colwise().squaredNorm().minCoeff(&label[i]);
    }
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(d, k);
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(k);
    for (int i = 0; i < n; ++i) {
      sums.col(label[i]) += data.col(i);
      counts(label[i]) += 1.0;
    }
    for (int c = 0; c < k; ++c) {
      if (counts(c) > 0) centres.col(c) = sums.col(c) / counts(c);
    }
  }

  // Initial mixture from the hard assignment.
  DiagonalGmm gmm;
  gmm.means = centres;
  gmm.variances = Eigen::MatrixXd::Constant(d, k, options.variance_floor);
  gmm.weights = Eigen::VectorXd::Constant(k, 1.0 / k);
  {
    Eigen::MatrixXd sq = Eigen::MatrixXd::Zero(d, k);
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(k);
    for (int i = 0; i < n; ++i) {
      const int c = k > 1 ? label[i] : 0;
      sq.col(c) += (data.col(i) - centres.col(c)).cwiseAbs2();
      counts(c) += 1.0;
    }
    for (int c = 0; c < k; ++c) {
      if (counts(c) > 0) {
        gmm.variances.col(c) = (sq.col(c) / counts(c)).cwiseMax(options.variance_floor);
        gmm.weights(c) = std::max(counts(c), 1.0) / n;
      }
    }
    gmm.weights /= gmm.weights.sum();
  }
  gmm.Finalize();

  // EM.
  Eigen::MatrixXd resp(k, n);
  Eigen::VectorXd terms(k);
  for (int it = 0; it < options.em_iterations; ++it) {
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < k; ++c) {
        const double m =
            (data.col(i) - gmm.means.col(c)).cwiseAbs2().cwiseQuotient(gmm.variances.col(c)).sum();
        terms(c) = std::log(std::max(gmm.weights(c), 1e-300)) -
                   0.5 * (gmm.variances.col(c).array().log().sum() + m);
      }
      resp.col(i) = (terms.array() - LogSumExp(terms)).exp();
    }
    const Eigen::VectorXd mass = resp.rowwise().sum();
    for (int c = 0; c < k; ++c) {
      if (mass(c) < 1e-9) continue;  // an empty component keeps its parameters
      const Eigen::VectorXd mu = data * resp.row(c).transpose() / mass(c);
      Eigen::VectorXd var = Eigen::VectorXd::Zero(d);
      for (int i = 0; i < n; ++i) var += resp(c, i) * (data.col(i) - mu).cwiseAbs2();
      gmm.means.col(c) = mu;
      gmm.variances.col(c) = (var / mass(c)).cwiseMax(options.variance_floor);
      gmm.weights(c) = mass(c) / n;
    }
    gmm.weights /= gmm.weights.sum();
  }
  gmm.Finalize();
  return gmm;
}

}  // namespace takeoff::recognize
