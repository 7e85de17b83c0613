#include "takeoff/motion/causal_differentiator.h"

#include <algorithm>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"
#include "takeoff/motion/savitzky_golay.h"

namespace takeoff {

void CausalDifferentiator::Options::Check() const {
  CheckOption(polynomial_order >= 0, "polynomial_order", polynomial_order, "polynomial_order >= 0");
  CheckOption(history_frames > polynomial_order, "history_frames", history_frames,
              "history_frames > polynomial_order");
  CheckOption(delay_frames >= 0, "delay_frames", delay_frames, "delay_frames >= 0");
  CheckOption(delay_frames < history_frames, "delay_frames", delay_frames,
              "delay_frames < history_frames");
}

CausalDifferentiator::CausalDifferentiator(const Options& options, int num_channels, double fps)
    : options_(options), fps_(fps) {
  options_.Check();
  CheckOption(num_channels > 0, "num_channels", num_channels, "num_channels > 0");
  CheckOption(fps > 0.0, "fps", fps, "fps > 0");
  history_ = Eigen::MatrixXd::Zero(num_channels, options_.history_frames);
  value_ = Eigen::VectorXd::Zero(num_channels);
  first_ = Eigen::VectorXd::Zero(num_channels);
  second_ = Eigen::VectorXd::Zero(num_channels);
  for (int n = 1; n <= options_.history_frames; ++n) {
    const int order = std::min(options_.polynomial_order, n - 1);
    const int eval_index = std::max(0, n - 1 - options_.delay_frames);
    weights_.push_back(SavitzkyGolayFilter::Weights(n, eval_index, order));
  }
}

void CausalDifferentiator::Reset() {
  count_ = 0;
  newest_ = -1;
  value_.setZero();
  first_.setZero();
  second_.setZero();
}

void CausalDifferentiator::Update(const Eigen::Ref<const Eigen::VectorXd>& sample, bool valid) {
  if (!valid) {
    Reset();
    return;
  }
  TAKEOFF_CHECK(sample.size() == history_.rows());
  const int capacity = options_.history_frames;
  newest_ = (newest_ + 1) % capacity;
  history_.col(newest_) = sample;
  count_ = std::min(count_ + 1, capacity);
  const Eigen::Matrix<double, 3, Eigen::Dynamic>& weights = weights_[count_ - 1];
  value_.setZero();
  first_.setZero();
  second_.setZero();
  // Oldest sample first, matching the weights' order.
  const int oldest = (newest_ - count_ + 1 + capacity) % capacity;
  for (int j = 0; j < count_; ++j) {
    const auto column = history_.col((oldest + j) % capacity);
    value_ += weights(0, j) * column;
    first_ += weights(1, j) * column;
    second_ += weights(2, j) * column;
  }
  first_ *= fps_;
  second_ *= fps_ * fps_;
}

}  // namespace takeoff
