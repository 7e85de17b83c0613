#include "takeoff/motion/savitzky_golay.h"

#include <Eigen/QR>
#include <algorithm>
#include <string>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"

namespace takeoff {

void SavitzkyGolayFilter::Options::Check() const {
  CheckOption(half_window > 0, "half_window", half_window, "half_window > 0");
  CheckOption(polynomial_order >= 0, "polynomial_order", polynomial_order, "polynomial_order >= 0");
  CheckOption(polynomial_order <= 2 * half_window, "polynomial_order", polynomial_order,
              "polynomial_order <= 2 * half_window");
}

SavitzkyGolayFilter::SavitzkyGolayFilter(const Options& options) : options_(options) {
  options_.Check();
  centre_weights_ =
      Weights(2 * options_.half_window + 1, options_.half_window, options_.polynomial_order);
}

Eigen::Matrix<double, 3, Eigen::Dynamic> SavitzkyGolayFilter::Weights(int window_size,
                                                                      int eval_index, int order) {
  TAKEOFF_CHECK(window_size > 0 && eval_index >= 0 && eval_index < window_size);
  TAKEOFF_CHECK(order >= 0 && order < window_size);
  // Vandermonde matrix in frame offsets from the evaluation sample; offsets
  // of a few frames keep it well conditioned.
  Eigen::MatrixXd vandermonde(window_size, order + 1);
  for (int j = 0; j < window_size; ++j) {
    const double offset = j - eval_index;
    double power = 1.0;
    for (int k = 0; k <= order; ++k) {
      vandermonde(j, k) = power;
      power *= offset;
    }
  }
  // Row k of the pseudo-inverse maps samples to the k-th coefficient.
  const Eigen::MatrixXd pseudo_inverse =
      vandermonde.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(window_size, window_size));
  Eigen::Matrix<double, 3, Eigen::Dynamic> weights =
      Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, window_size);
  weights.row(0) = pseudo_inverse.row(0);
  if (order >= 1) weights.row(1) = pseudo_inverse.row(1);
  if (order >= 2) weights.row(2) = 2.0 * pseudo_inverse.row(2);
  return weights;
}

SignalDerivatives SavitzkyGolayFilter::Apply(const Eigen::MatrixXd& samples,
                                             const std::vector<bool>& valid, double fps) const {
  CheckOption(fps > 0.0, "fps", fps, "fps > 0");
  CheckOption(static_cast<double>(valid.size()) == static_cast<double>(samples.cols()),
              "valid.size()", static_cast<double>(valid.size()),
              "valid.size() == samples.cols() = " + std::to_string(samples.cols()));
  const int num_frames = static_cast<int>(samples.cols());
  const int num_channels = static_cast<int>(samples.rows());
  SignalDerivatives out;
  out.value = Eigen::MatrixXd::Zero(num_channels, num_frames);
  out.first = Eigen::MatrixXd::Zero(num_channels, num_frames);
  out.second = Eigen::MatrixXd::Zero(num_channels, num_frames);
  out.valid = valid;
  out.first_valid.assign(num_frames, false);
  out.second_valid.assign(num_frames, false);

  const int window = 2 * options_.half_window + 1;
  // Weights for off-centre evaluations, cached by (window, eval index, order).
  std::map<std::tuple<int, int, int>, Eigen::Matrix<double, 3, Eigen::Dynamic>> cache;

  int run_begin = 0;
  while (run_begin < num_frames) {
    if (!valid[run_begin]) {
      ++run_begin;
      continue;
    }
    int run_end = run_begin;  // one past the last valid frame of this run
    while (run_end < num_frames && valid[run_end]) ++run_end;
    const int run_length = run_end - run_begin;
    const int size = std::min(window, run_length);
    const int order = std::min(options_.polynomial_order, size - 1);
    for (int frame = run_begin; frame < run_end; ++frame) {
      // Window start: centred where possible, slid inwards at the run's ends.
      const int start = std::clamp(frame - options_.half_window, run_begin, run_end - size);
      const int eval_index = frame - start;
      const Eigen::Matrix<double, 3, Eigen::Dynamic>* weights = nullptr;
      if (size == window && eval_index == options_.half_window &&
          order == options_.polynomial_order) {
        weights = &centre_weights_;
      } else {
        const auto key = std::make_tuple(size, eval_index, order);
        auto it = cache.find(key);
        if (it == cache.end()) it = cache.emplace(key, Weights(size, eval_index, order)).first;
        weights = &it->second;
      }
      const auto block = samples.middleCols(start, size);
      out.value.col(frame).noalias() = block * weights->row(0).transpose();
      if (order >= 1) {
        out.first.col(frame).noalias() = fps * (block * weights->row(1).transpose());
        out.first_valid[frame] = true;
      }
      if (order >= 2) {
        out.second.col(frame).noalias() = (fps * fps) * (block * weights->row(2).transpose());
        out.second_valid[frame] = true;
      }
    }
    run_begin = run_end;
  }
  return out;
}

SignalDerivatives SavitzkyGolayFilter::Apply(const std::vector<double>& samples,
                                             const std::vector<bool>& valid, double fps) const {
  const Eigen::MatrixXd row = Eigen::Map<const Eigen::MatrixXd>(
      samples.data(), 1, static_cast<Eigen::Index>(samples.size()));
  return Apply(row, valid, fps);
}

}  // namespace takeoff
