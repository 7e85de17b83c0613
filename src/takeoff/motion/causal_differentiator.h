#pragma once

// Causal smoothing differentiator for live use: each new frame's estimate
// uses only that frame and the ones before it.
//
// The estimate is the least-squares polynomial of `polynomial_order` fitted
// to the last `history_frames` consecutive valid samples, evaluated
// `delay_frames` before the newest one. With delay 0 the estimate has no lag
// on polynomials up to the order (it is exact on them) and pays for it with
// more noise; every frame of delay buys smoothing at a lag of exactly that
// many frames, so the lag is bounded by `delay_frames` by construction. An
// invalid frame clears the history: nothing is differentiated across a gap.
// Storage is allocated once, at construction; Update() does not allocate.

#include <Eigen/Core>
#include <vector>

namespace takeoff {

// One-sided polynomial smoothing differentiator over a fixed history.
class CausalDifferentiator {
 public:
  struct Options {
    int history_frames = 8;    // samples fitted; > polynomial_order
    int polynomial_order = 2;  // fitted degree; >= 0
    int delay_frames = 0;      // evaluation point before the newest sample; < history_frames
    void Check() const;        // throws InvalidOptions naming the field
  };

  // `num_channels` values per frame, sampled at `fps`.
  CausalDifferentiator(const Options& options, int num_channels, double fps);

  // Adds the next frame; `valid` false (a lost frame) clears the history and
  // `sample` is ignored. `sample` must have num_channels entries.
  void Update(const Eigen::Ref<const Eigen::VectorXd>& sample, bool valid);

  // Forgets the history.
  void Reset();

  // Estimate at the newest frame minus delay_frames; meaningful when has_value().
  const Eigen::VectorXd& value() const { return value_; }
  // First derivative, units per second; meaningful when has_first().
  const Eigen::VectorXd& first() const { return first_; }
  // Second derivative, units per second²; meaningful when has_second().
  const Eigen::VectorXd& second() const { return second_; }
  // Whether the last Update() produced a value (its frame was valid).
  bool has_value() const { return count_ > 0; }
  // Whether enough consecutive valid samples exist for a first derivative.
  bool has_first() const { return count_ >= 2 && options_.polynomial_order >= 1; }
  // Whether enough consecutive valid samples exist for a second derivative.
  bool has_second() const { return count_ >= 3 && options_.polynomial_order >= 2; }
  // Number of consecutive valid samples in the history (at most history_frames).
  int count() const { return count_; }

 private:
  Options options_;
  double fps_;
  Eigen::MatrixXd history_;  // channels × history_frames ring buffer
  int newest_ = -1;          // column of the newest sample
  int count_ = 0;
  // weights_[n-1]: 3 × n weights for a history of n samples, oldest first.
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> weights_;
  Eigen::VectorXd value_, first_, second_;
};

}  // namespace takeoff
