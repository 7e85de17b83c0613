#pragma once

// Savitzky–Golay smoothing differentiator for per-frame signals read from a
// file (all frames known in advance).
//
// Each output frame is the value and the first and second time derivatives,
// at that frame, of the least-squares polynomial of `polynomial_order` fitted
// to the 2·half_window+1 samples around it (Savitzky & Golay 1964). Near the
// ends of a run of valid frames the window slides inwards so it keeps its
// length and the polynomial is evaluated off-centre: the result is still
// exact for polynomials up to `polynomial_order`. Invalid frames split the
// series into runs and no window ever spans one, so nothing is differentiated
// across a gap. A run shorter than the window uses all of its samples with
// the order lowered to fit; a derivative the lowered order cannot express is
// marked unavailable instead of being set to zero silently.

#include <Eigen/Core>
#include <map>
#include <tuple>
#include <vector>

namespace takeoff {

// Smoothed samples and their derivatives; columns are frames, rows channels.
struct SignalDerivatives {
  Eigen::MatrixXd value;           // smoothed signal, channel units
  Eigen::MatrixXd first;           // d/dt, units per second
  Eigen::MatrixXd second;          // d²/dt², units per second²
  std::vector<bool> valid;         // frame was valid in the input (value is set)
  std::vector<bool> first_valid;   // `first` is available at this frame
  std::vector<bool> second_valid;  // `second` is available at this frame
};

// Offline smoothing differentiator; immutable after construction, thread-safe.
class SavitzkyGolayFilter {
 public:
  struct Options {
    int half_window = 4;       // window is 2*half_window+1 frames; > 0
    int polynomial_order = 3;  // fitted degree; 0 <= order <= 2*half_window
    void Check() const;        // throws InvalidOptions naming the field
  };

  explicit SavitzkyGolayFilter(const Options& options);

  // Smooths and differentiates `samples` (channels × frames) sampled at `fps`;
  // `valid[f]` false marks a lost frame whose column is ignored (may be NaN).
  // Throws InvalidOptions when fps <= 0 or valid.size() != samples.cols().
  SignalDerivatives Apply(const Eigen::MatrixXd& samples, const std::vector<bool>& valid,
                          double fps) const;

  // Convenience for one channel.
  SignalDerivatives Apply(const std::vector<double>& samples, const std::vector<bool>& valid,
                          double fps) const;

  // Weights (3 × window_size: rows value, first, second derivative per frame
  // and per frame², i.e. not yet scaled by fps) of the polynomial of degree
  // `order` fitted to `window_size` uniformly spaced samples, evaluated at
  // sample `eval_index`.
  static Eigen::Matrix<double, 3, Eigen::Dynamic> Weights(int window_size, int eval_index,
                                                          int order);

  const Options& options() const { return options_; }

 private:
  Options options_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> centre_weights_;  // the interior window
};

}  // namespace takeoff
