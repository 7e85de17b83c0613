#pragma once

// Hidden Markov model algorithms over precomputed per-frame emission
// log-likelihoods (states × frames), so that emission densities, masks and
// constraints stay with the caller. An emission of -inf forbids a state at
// a frame; a column of zeros is an uninformative (lost) frame.
//
//   Forward()          scaled forward algorithm (Rabiner 1989): the filtered
//                      state probabilities of every frame sum to one, the
//                      log-likelihood is the sum of the log scale factors.
//   Viterbi()          the most likely state sequence, in log space.
//   FixedLagViterbi    online Viterbi with a bounded lag: the state of frame
//                      t - lag is decided at frame t, from the best partial
//                      path ending then (memory and time per frame O(N² + N·lag)).

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace takeoff::recognize {

// A discrete-state Markov chain: initial and transition probabilities.
struct MarkovChain {
  Eigen::VectorXd log_initial;     // N; log P(state at frame 0)
  Eigen::MatrixXd log_transition;  // N × N; (i, j) = log P(j at t+1 | i at t)
  int size() const { return static_cast<int>(log_initial.size()); }
  // Throws LogicError unless the sizes agree and every row (and the initial
  // vector) sums to one within 1e-6.
  void Validate() const;
};

// Result of Forward().
struct ForwardResult {
  Eigen::MatrixXd alpha;      // N × T; column t = P(state at t | frames 0..t), sums to one
  Eigen::VectorXd log_scale;  // T; log P(frame t | frames 0..t-1)
  double log_likelihood = 0;  // log P(frames 0..T-1); -inf when no path is possible
};

// Scaled forward pass. `log_emission` is N × T. If no state is possible at
// some frame the log-likelihood is -inf and alpha from then on is uniform.
// `final_state`, when set, requires the path to end there (the likelihood
// then includes that requirement; alpha stays the filtered distribution).
ForwardResult Forward(const MarkovChain& chain, const Eigen::MatrixXd& log_emission,
                      std::optional<int> final_state = std::nullopt);

// Result of Viterbi().
struct ViterbiResult {
  std::vector<int> states;  // T; empty when no path is possible
  double log_probability = 0;
};

// Most likely state sequence (ties go to the lower state index).
ViterbiResult Viterbi(const MarkovChain& chain, const Eigen::MatrixXd& log_emission);

// Online Viterbi with bounded lag. Preallocated; Update() does not allocate.
class FixedLagViterbi {
 public:
  // `lag` >= 0 frames; `chain` is copied.
  FixedLagViterbi(const MarkovChain& chain, int lag);
  // Adds frame t's emissions (N entries). Returns the state decided for frame
  // t - lag once t >= lag.
  std::optional<int> Update(const Eigen::Ref<const Eigen::VectorXd>& log_emission);
  // Decides the frames still pending (the last `lag` ones), oldest first, and resets.
  std::vector<int> Finish();
  int lag() const { return lag_; }

 private:
  int Traceback(int steps) const;  // state `steps` frames before the newest on the best path
  MarkovChain chain_;
  int lag_;
  Eigen::VectorXd delta_, next_;
  Eigen::MatrixXi back_;  // N × (lag + 1) ring of back-pointers
  int t_ = 0;             // frames seen
};

}  // namespace takeoff::recognize
