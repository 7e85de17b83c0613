// Forward, Viterbi and fixed-lag Viterbi against brute force and known chains.

#include "takeoff/recognize/hmm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "takeoff/core/error.h"

namespace takeoff::recognize {
namespace {

// A random chain with N states (every transition possible).
MarkovChain RandomChain(int n, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0.05, 1.0);
  MarkovChain c;
  Eigen::VectorXd init(n);
  Eigen::MatrixXd trans(n, n);
  for (int i = 0; i < n; ++i) {
    init(i) = u(*rng);
    for (int j = 0; j < n; ++j) trans(i, j) = u(*rng);
    trans.row(i) /= trans.row(i).sum();
  }
  init /= init.sum();
  c.log_initial = init.array().log();
  c.log_transition = trans.array().log();
  return c;
}

Eigen::MatrixXd RandomEmissions(int n, int t, std::mt19937* rng) {
  std::normal_distribution<double> g(-20.0, 15.0);  // far from 0, as real log densities are
  Eigen::MatrixXd e(n, t);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < t; ++k) e(i, k) = g(*rng);
  }
  return e;
}

// Log-likelihood and best path by enumerating every state sequence.
void BruteForce(const MarkovChain& c, const Eigen::MatrixXd& e, double* log_likelihood,
                std::vector<int>* best_path) {
  const int n = c.size(), t = static_cast<int>(e.cols());
  std::vector<int> path(t, 0);
  double total = 0.0, best = -INFINITY, shift = e.colwise().maxCoeff().sum();
  while (true) {
    double lp = c.log_initial(path[0]) + e(path[0], 0);
    for (int k = 1; k < t; ++k) lp += c.log_transition(path[k - 1], path[k]) + e(path[k], k);
    total += std::exp(lp - shift);
    if (lp > best) {
      best = lp;
      *best_path = path;
    }
    int k = t - 1;
    while (k >= 0 && ++path[k] == n) path[k--] = 0;
    if (k < 0) break;
  }
  *log_likelihood = std::log(total) + shift;
}

TEST(Forward, FilteredProbabilitiesSumToOne) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 2 + trial % 6, t = 5 + trial;
    const MarkovChain c = RandomChain(n, &rng);
    const ForwardResult f = Forward(c, RandomEmissions(n, t, &rng));
    ASSERT_TRUE(std::isfinite(f.log_likelihood));
    for (int k = 0; k < t; ++k) {
      ASSERT_NEAR(f.alpha.col(k).sum(), 1.0, 1e-12) << "trial " << trial << " frame " << k;
      ASSERT_GE(f.alpha.col(k).minCoeff(), 0.0);
    }
  }
}

TEST(Forward, LikelihoodMatchesEnumerationOfAllPaths) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 3, t = 3 + trial % 4;
    const MarkovChain c = RandomChain(n, &rng);
    const Eigen::MatrixXd e = RandomEmissions(n, t, &rng);
    double expected = 0;
    std::vector<int> best;
    BruteForce(c, e, &expected, &best);
    ASSERT_NEAR(Forward(c, e).log_likelihood, expected, 1e-9 * std::abs(expected));
  }
}

TEST(Forward, LongSequenceDoesNotUnderflow) {
  std::mt19937 rng(3);
  const MarkovChain c = RandomChain(4, &rng);
  const ForwardResult f = Forward(c, RandomEmissions(4, 20000, &rng));
  EXPECT_TRUE(std::isfinite(f.log_likelihood));
  EXPECT_LT(f.log_likelihood, -1e5);
}

TEST(Forward, ImpossibleFrameGivesMinusInfinity) {
  std::mt19937 rng(5);
  const MarkovChain c = RandomChain(3, &rng);
  Eigen::MatrixXd e = RandomEmissions(3, 6, &rng);
  e.col(2).setConstant(-INFINITY);
  EXPECT_EQ(Forward(c, e).log_likelihood, -INFINITY);
}

TEST(Forward, UnreachableFinalStateGivesMinusInfinity) {
  // Left to right over 3 states: the last is reached after 2 steps at the earliest.
  MarkovChain c;
  c.log_initial = Eigen::Vector3d(0.0, -INFINITY, -INFINITY);
  Eigen::Matrix3d p;
  p << 0.5, 0.5, 0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 1.0;
  c.log_transition = p.array().log();
  EXPECT_EQ(Forward(c, Eigen::MatrixXd::Zero(3, 2), 2).log_likelihood, -INFINITY);
  EXPECT_NEAR(Forward(c, Eigen::MatrixXd::Zero(3, 3), 2).log_likelihood, std::log(0.25), 1e-12);
}

TEST(Viterbi, MatchesEnumerationOfAllPaths) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 3, t = 3 + trial % 4;
    const MarkovChain c = RandomChain(n, &rng);
    const Eigen::MatrixXd e = RandomEmissions(n, t, &rng);
    double ll = 0;
    std::vector<int> best;
    BruteForce(c, e, &ll, &best);
    ASSERT_EQ(Viterbi(c, e).states, best) << "trial " << trial;
  }
}

// A left-to-right chain 0 -> 1 -> 2 -> 3 (absorbing) with unit-variance
// Gaussian emissions at means 0, 3, 6, 9.
struct KnownChain {
  MarkovChain chain;
  std::vector<int> states;
  Eigen::MatrixXd log_emission;
};

KnownChain SampleKnownChain(int frames, uint32_t seed) {
  const int n = 4;
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    p(i, i) = i + 1 < n ? 0.95 : 1.0;
    if (i + 1 < n) p(i, i + 1) = 0.05;
  }
  KnownChain k;
  k.chain.log_initial = Eigen::VectorXd::Constant(n, -INFINITY);
  k.chain.log_initial(0) = 0.0;
  k.chain.log_transition = p.array().log();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  k.log_emission.resize(n, frames);
  int s = 0;
  for (int t = 0; t < frames; ++t) {
    if (t > 0 && s + 1 < n && u(rng) < p(s, s + 1)) ++s;
    k.states.push_back(s);
    const double x = 3.0 * s + noise(rng);
    for (int i = 0; i < n; ++i) k.log_emission(i, t) = -0.5 * std::pow(x - 3.0 * i, 2) - 0.9189;
  }
  return k;
}

TEST(Viterbi, RecoversAKnownChain) {
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    const KnownChain k = SampleKnownChain(200, seed);
    const ViterbiResult v = Viterbi(k.chain, k.log_emission);
    ASSERT_EQ(v.states.size(), k.states.size());
    int wrong = 0;
    for (size_t t = 0; t < v.states.size(); ++t) wrong += v.states[t] != k.states[t];
    EXPECT_LE(wrong, 2) << "seed " << seed;  // at most a frame at a boundary or two
    for (size_t t = 1; t < v.states.size(); ++t) ASSERT_GE(v.states[t], v.states[t - 1]);
  }
}

TEST(FixedLagViterbi, EqualsViterbiWhenTheLagCoversTheSequence) {
  std::mt19937 rng(17);
  const MarkovChain c = RandomChain(5, &rng);
  const Eigen::MatrixXd e = RandomEmissions(5, 40, &rng);
  FixedLagViterbi online(c, 40);
  for (int t = 0; t < 40; ++t) ASSERT_FALSE(online.Update(e.col(t)).has_value());
  EXPECT_EQ(online.Finish(), Viterbi(c, e).states);
}

TEST(FixedLagViterbi, DecidesEachFrameAfterExactlyTheLag) {
  const KnownChain k = SampleKnownChain(300, 4);
  const int lag = 8;
  FixedLagViterbi online(k.chain, lag);
  std::vector<int> decided;
  for (int t = 0; t < 300; ++t) {
    const std::optional<int> s = online.Update(k.log_emission.col(t));
    ASSERT_EQ(s.has_value(), t >= lag) << t;
    if (s) decided.push_back(*s);
  }
  const std::vector<int> rest = online.Finish();
  EXPECT_EQ(static_cast<int>(rest.size()), lag);
  decided.insert(decided.end(), rest.begin(), rest.end());
  const std::vector<int> offline = Viterbi(k.chain, k.log_emission).states;
  int differ = 0;
  for (int t = 0; t < 300; ++t) differ += decided[t] != offline[t];
  EXPECT_LE(differ, 3);
}

TEST(MarkovChain, ValidateRejectsRowsThatDoNotSumToOne) {
  std::mt19937 rng(1);
  MarkovChain c = RandomChain(3, &rng);
  EXPECT_NO_THROW(c.Validate());
  c.log_transition(1, 2) = 0.0;
  EXPECT_THROW(c.Validate(), LogicError);
}

}  // namespace
}  // namespace takeoff::recognize
