#include "takeoff/recognize/hmm.h"

#include <cmath>
#include <limits>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"

namespace takeoff::recognize {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// exp() of every entry with exp(-inf) = 0 exactly (Eigen's vectorised exp
// clamps its argument near -709, so it would give 1e-308 for a forbidden
// transition or state, and impossible paths would look merely unlikely).
template <typename Derived>
Eigen::MatrixXd ExactExp(const Eigen::MatrixBase<Derived>& m) {
  return m.unaryExpr([](double v) { return std::exp(v); });
}

}  // namespace

void MarkovChain::Validate() const {
  const int n = size();
  if (n == 0 || log_transition.rows() != n || log_transition.cols() != n) {
    throw LogicError("MarkovChain: sizes disagree");
  }
  if (std::abs(log_initial.array().exp().sum() - 1.0) > 1e-6) {
    throw LogicError("MarkovChain: initial probabilities do not sum to one");
  }
  for (int i = 0; i < n; ++i) {
    if (std::abs(log_transition.row(i).array().exp().sum() - 1.0) > 1e-6) {
      throw LogicError("MarkovChain: transition row " + std::to_string(i) + " does not sum to one");
    }
  }
}

ForwardResult Forward(const MarkovChain& chain, const Eigen::MatrixXd& log_emission,
                      std::optional<int> final_state) {
  const int n = chain.size();
  const int frames = static_cast<int>(log_emission.cols());
  TAKEOFF_CHECK(log_emission.rows() == n);
  TAKEOFF_CHECK(!final_state || (*final_state >= 0 && *final_state < n));
  ForwardResult r;
  r.alpha.resize(n, frames);
  r.log_scale.resize(frames);
  const Eigen::MatrixXd transition = ExactExp(chain.log_transition);
  Eigen::VectorXd predicted = ExactExp(chain.log_initial);
  bool impossible = false;
  for (int t = 0; t < frames; ++t) {
    if (t > 0) predicted.noalias() = transition.transpose() * r.alpha.col(t - 1);
    const double peak = log_emission.col(t).maxCoeff();
    Eigen::VectorXd a = predicted;
    if (std::isfinite(peak)) {
      a.array() *= ExactExp((log_emission.col(t).array() - peak).matrix()).array();
    }
    const double sum = std::isfinite(peak) ? a.sum() : 0.0;
    if (sum > 0.0 && std::isfinite(sum)) {
      r.alpha.col(t) = a / sum;
      r.log_scale(t) = std::log(sum) + peak;
    } else {
      impossible = true;
      r.alpha.col(t).setConstant(1.0 / n);
      r.log_scale(t) = kNegInf;
    }
  }
  r.log_likelihood = impossible ? kNegInf : r.log_scale.sum();
  if (final_state && !impossible && frames > 0) {
    const double p = r.alpha(*final_state, frames - 1);
    r.log_likelihood = p > 0.0 ? r.log_likelihood + std::log(p) : kNegInf;
  }
  return r;
}

ViterbiResult Viterbi(const MarkovChain& chain, const Eigen::MatrixXd& log_emission) {
  const int n = chain.size();
  const int frames = static_cast<int>(log_emission.cols());
  TAKEOFF_CHECK(log_emission.rows() == n);
  ViterbiResult r;
  if (frames == 0) return r;
  Eigen::MatrixXi back(n, frames);
  Eigen::VectorXd delta = chain.log_initial + log_emission.col(0);
  Eigen::VectorXd next(n);
  for (int t = 1; t < frames; ++t) {
    for (int j = 0; j < n; ++j) {
      double best = kNegInf;
      int arg = 0;
      for (int i = 0; i < n; ++i) {
        const double v = delta(i) + chain.log_transition(i, j);
        if (v > best) {
          best = v;
          arg = i;
        }
      }
      next(j) = best + log_emission(j, t);
      back(j, t) = arg;
    }
    delta.swap(next);
  }
  int state = 0;
  r.log_probability = delta.maxCoeff(&state);
  if (!std::isfinite(r.log_probability)) return r;
  r.states.assign(frames, 0);
  for (int t = frames - 1; t >= 0; --t) {
    r.states[t] = state;
    if (t > 0) state = back(state, t);
  }
  return r;
}

FixedLagViterbi::FixedLagViterbi(const MarkovChain& chain, int lag) : chain_(chain), lag_(lag) {
  CheckOption(lag >= 0, "lag", lag, "lag >= 0");
  const int n = chain.size();
  delta_.resize(n);
  next_.resize(n);
  back_.setZero(n, lag + 1);
}

int FixedLagViterbi::Traceback(int steps) const {
  int state = 0;
  delta_.maxCoeff(&state);
  const int slots = lag_ + 1;
  for (int s = 0; s < steps; ++s) {
    const int t = t_ - 1 - s;  // frame whose back-pointer leads to t - 1
    state = back_(state, t % slots);
  }
  return state;
}

std::optional<int> FixedLagViterbi::Update(const Eigen::Ref<const Eigen::VectorXd>& log_emission) {
  const int n = chain_.size();
  TAKEOFF_DCHECK(log_emission.size() == n);
  const int slot = t_ % (lag_ + 1);
  if (t_ == 0) {
    delta_ = chain_.log_initial + log_emission;
    back_.col(slot).setZero();
  } else {
    for (int j = 0; j < n; ++j) {
      double best = kNegInf;
      int arg = 0;
      for (int i = 0; i < n; ++i) {
        const double v = delta_(i) + chain_.log_transition(i, j);
        if (v > best) {
          best = v;
          arg = i;
        }
      }
      next_(j) = best + log_emission(j);
      back_(j, slot) = arg;
    }
    delta_.swap(next_);
  }
  // Keep the scores bounded over long sequences.
  const double peak = delta_.maxCoeff();
  if (std::isfinite(peak)) delta_.array() -= peak;
  ++t_;
  if (t_ - 1 < lag_) return std::nullopt;
  return Traceback(lag_);
}

std::vector<int> FixedLagViterbi::Finish() {
  const int pending = std::min(t_, lag_);
  std::vector<int> states(pending);
  for (int s = 0; s < pending; ++s) states[pending - 1 - s] = Traceback(s);
  t_ = 0;
  return states;
}

}  // namespace takeoff::recognize
