#include "takeoff/recognize/recognizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"

namespace takeoff::recognize {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// Whether state i belongs to a flight chain.
std::vector<bool> FlightStates(const RecognizerModel& model) {
  std::vector<bool> flight(model.states.size(), false);
  for (const FlightChain& c : model.chains) {
    for (int s : c.states) flight[s] = true;
  }
  return flight;
}

// `chain` with probability `epsilon` spread over every transition (rows still sum to one).
MarkovChain AnyTransition(MarkovChain chain, double epsilon) {
  const double n = chain.size();
  chain.log_transition =
      ((1.0 - epsilon) * chain.log_transition.array().exp() + epsilon / n).log().matrix();
  return chain;
}

double Logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// Classifies one flight from its per-chain scores.
void Classify(const RecognizerModel& model, const RecognizerOptions& options, int frames,
              double fps, RecognizedJump* jump) {
  const int generic = model.generic();
  const int unknown_chain = model.ChainIndex("unknown");
  int best = -1;
  for (int c = 0; c < generic; ++c) {
    if (std::isfinite(jump->log_likelihood[c]) &&
        (best < 0 || jump->log_likelihood[c] > jump->log_likelihood[best])) {
      best = c;
    }
  }
  const double ll_generic = jump->log_likelihood[generic];
  if (best < 0 || frames <= 0) {
    jump->skill = "unknown";
    jump->confidence = 0.0;
    jump->chain = std::isfinite(ll_generic) ? generic : -1;
    return;
  }
  // Tempered posterior over the classes.
  const double weight = std::min(1.0, options.independent_frames_per_s / fps);
  double total = 0.0;
  for (int c = 0; c < generic; ++c) {
    if (std::isfinite(jump->log_likelihood[c])) {
      total += std::exp(weight * (jump->log_likelihood[c] - jump->log_likelihood[best]));
    }
  }
  const double posterior = 1.0 / total;
  // The unknown test on the plain densities (the robust scores when there are none).
  const std::vector<double>& plain = jump->plain_log_likelihood.size() == jump->log_likelihood.size()
                                         ? jump->plain_log_likelihood
                                         : jump->log_likelihood;
  const double plain_generic = plain[generic];
  jump->ratio_per_frame = std::isfinite(plain_generic)
                              ? (plain[best] - plain_generic) / frames
                              : std::numeric_limits<double>::infinity();
  jump->novelty_per_frame = std::isfinite(plain_generic) ? plain_generic / frames : kNegInf;
  const double margin = std::min(jump->ratio_per_frame - model.ratio_threshold,
                                 jump->novelty_per_frame - model.novelty_threshold);
  const bool failed_test = options.unknown_test && margin < 0.0;
  if (best == unknown_chain) {
    jump->skill = "unknown";
    jump->confidence = posterior;
    jump->chain = best;
  } else if (failed_test) {
    jump->skill = "unknown";
    jump->confidence = Logistic(-weight * frames * margin);
    jump->chain = unknown_chain >= 0 && std::isfinite(jump->log_likelihood[unknown_chain])
                      ? unknown_chain
                      : generic;
  } else {
    jump->skill = model.chains[best].name;
    jump->confidence =
        options.unknown_test ? posterior * Logistic(weight * frames * margin) : posterior;
    jump->chain = best;
  }
}

// Applies the model's learned start and end corrections to every jump,
// within its own frames: a start no later than its take-off and after the
// previous jump's landing, an end no earlier than its landing and before the
// next take-off, neither on a lost frame. Frames the jump gains take the
// phase of its first (last) frame; frames it loses become `stand`.
void ShiftBoundaries(const RecognizerModel& model, const FeatureSeries& features,
                     Recognition* r) {
  const int frames = features.size();
  const int start_shift = static_cast<int>(std::lround(model.start_shift_s * features.fps));
  const int end_shift = static_cast<int>(std::lround(model.end_shift_s * features.fps));
  if ((start_shift == 0 && end_shift == 0) || frames == 0) return;
  for (size_t k = 0; k < r->jumps.size(); ++k) {
    RecognizedJump& jump = r->jumps[k];
    const int lowest = k > 0 ? r->jumps[k - 1].landing_frame + 1 : 0;
    const int highest = k + 1 < r->jumps.size() ? r->jumps[k + 1].takeoff_frame - 1 : frames - 1;
    const int old_start = jump.start_frame, old_end = jump.end_frame;
    int start = std::clamp(old_start + start_shift, std::min(lowest, old_start),
                           std::max(old_start, jump.takeoff_frame));
    while (start < old_start && !features.valid[start]) ++start;
    int end = std::clamp(old_end + end_shift, std::min(old_end, jump.landing_frame),
                         std::max(highest, old_end));
    while (end > old_end && !features.valid[end]) --end;
    if (old_start >= 0 && old_start < frames) {
      for (int t = start; t < old_start; ++t) r->phases[t] = r->phases[old_start];
    }
    for (int t = old_start; t < start; ++t) r->phases[t] = Phase::kStand;
    if (old_end >= 0 && old_end < frames) {
      for (int t = old_end + 1; t <= end; ++t) r->phases[t] = r->phases[old_end];
    }
    for (int t = end + 1; t <= old_end; ++t) r->phases[t] = Phase::kStand;
    jump.start_frame = start;
    jump.end_frame = end;
  }
}

}  // namespace

void RecognizerOptions::Check() const {
  CheckOption(independent_frames_per_s > 0.0, "independent_frames_per_s", independent_frames_per_s,
              "independent_frames_per_s > 0");
}

Eigen::MatrixXd EmissionLogLikelihoods(const RecognizerModel& model,
                                       const FeatureSeries& features) {
  return EmissionLogLikelihoods(model, features, model.EmissionCap());
}

Eigen::MatrixXd EmissionLogLikelihoods(const RecognizerModel& model, const FeatureSeries& features,
                                       double cap) {
  const int n = static_cast<int>(model.states.size());
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n, features.size());
  for (int t = 0; t < features.size(); ++t) {
    if (!features.valid[t]) continue;
    const Eigen::VectorXd x = model.Standardise(features.values.col(t));
    for (int i = 0; i < n; ++i) e(i, t) = model.states[i].emission.LogLikelihood(x, cap);
  }
  return e;
}

std::vector<double> ScoreFlight(const RecognizerModel& model, const Eigen::MatrixXd& log_emission,
                                int first, int last, double fps) {
  std::vector<double> scores(model.chains.size(), kNegInf);
  if (last < first) return scores;
  for (size_t c = 0; c < model.chains.size(); ++c) {
    const std::vector<int>& states = model.chains[c].states;
    Eigen::MatrixXd e(states.size(), last - first + 1);
    for (size_t k = 0; k < states.size(); ++k) {
      e.row(k) = log_emission.row(states[k]).segment(first, last - first + 1);
    }
    const MarkovChain chain = BuildFlightChain(model, static_cast<int>(c), fps);
    const ForwardResult f = Forward(chain, e, static_cast<int>(states.size()) - 1);
    const double stay =
        std::clamp(1.0 - 1.0 / (model.states[states.back()].mean_duration_s * fps), 0.0, 0.98);
    scores[c] = f.log_likelihood + std::log(1.0 - stay);
  }
  return scores;
}

Recognition RecognizeWithFlights(const RecognizerModel& model, const FeatureSeries& features,
                                 const std::vector<Flight>& flights,
                                 const RecognizerOptions& options) {
  options.Check();
  Recognition r;
  const int frames = features.size();
  r.phases.assign(frames, Phase::kOther);
  r.states.assign(frames, -1);
  Eigen::MatrixXd e = EmissionLogLikelihoods(model, features);
  const bool robust = std::isfinite(model.EmissionCap());
  const Eigen::MatrixXd plain =
      robust ? EmissionLogLikelihoods(model, features, std::numeric_limits<double>::infinity())
             : Eigen::MatrixXd();
  const std::vector<bool> is_flight = FlightStates(model);
  const int n = static_cast<int>(model.states.size());

  // Constraints: no flight state outside the flights.
  std::vector<int> chain_at(frames, -2);  // -2: not in a flight
  for (const Flight& flight : flights) {
    RecognizedJump jump;
    jump.takeoff_frame = flight.takeoff_frame;
    jump.landing_frame = flight.landing_frame;
    const int first = std::max(0, flight.takeoff_frame + 1);
    const int last = std::min(frames - 1, flight.landing_frame - 1);
    jump.log_likelihood = ScoreFlight(model, e, first, last, features.fps);
    if (robust) jump.plain_log_likelihood = ScoreFlight(model, plain, first, last, features.fps);
    Classify(model, options, last - first + 1, features.fps, &jump);
    if (jump.chain >= 0) {
      for (int t = first; t <= last; ++t) chain_at[t] = jump.chain;
    }
    r.jumps.push_back(std::move(jump));
  }
  for (int t = 0; t < frames; ++t) {
    for (int i = 0; i < n; ++i) {
      const bool allowed = chain_at[t] == -2 ? !is_flight[i] : model.states[i].chain == chain_at[t];
      if (!allowed) e(i, t) = kNegInf;
    }
  }
  ViterbiResult path = Viterbi(BuildNetwork(model, features.fps), e);
  if (path.states.empty()) {
    // Flights too close together for the phase chains between them (a
    // tracker's noise lifts the feet for a frame or two): decode again with
    // every transition allowed at a tiny probability, so that the phases
    // still follow the evidence and each jump keeps the skill its flight gave.
    path = Viterbi(AnyTransition(BuildNetwork(model, features.fps), 1e-9), e);
  }
  if (path.states.empty()) {
    r.message = "no state sequence fits the constraints";
    return r;
  }
  r.success = true;
  r.states = path.states;
  for (int t = 0; t < frames; ++t) r.phases[t] = model.states[path.states[t]].phase;
  // A flight no chain could explain (shorter than every chain) is still a flight.
  for (const RecognizedJump& jump : r.jumps) {
    if (jump.chain >= 0) continue;
    for (int t = std::max(0, jump.takeoff_frame + 1); t < std::min(frames, jump.landing_frame);
         ++t) {
      r.phases[t] = Phase::kFlight;
    }
  }
  // A jump's frames are frames with a pose: its start and end stop at a lost frame.
  const auto phase_at = [&](int t) {
    return features.valid[t] ? r.phases[t] : Phase::kOther;
  };
  // A run-up's crouch is short (0.12 s in the training motion), shorter than
  // the features' smoothing window, and the decoder may read it as standing;
  // a stand no longer than that window between a run-up and the take-off
  // does not end the run-up.
  const int run_up_gap =
      static_cast<int>(std::lround(model.features.smoothing_window_s * features.fps));
  for (RecognizedJump& jump : r.jumps) {
    int start = std::clamp(jump.takeoff_frame, 0, frames - 1);
    while (start > 0 &&
           (phase_at(start - 1) == Phase::kCrouch || phase_at(start - 1) == Phase::kTakeoff)) {
      --start;
    }
    // A run-up belongs to the jump (formats.md: start of the countermovement or run-up).
    int before_stand = start;
    while (before_stand > 0 && start - before_stand < run_up_gap &&
           phase_at(before_stand - 1) == Phase::kStand) {
      --before_stand;
    }
    if (before_stand > 0 && phase_at(before_stand - 1) == Phase::kApproach) start = before_stand;
    while (start > 0 && phase_at(start - 1) == Phase::kApproach) --start;
    int end = std::clamp(jump.landing_frame, 0, frames - 1);
    while (end + 1 < frames && phase_at(end + 1) == Phase::kLanding) ++end;
    jump.start_frame = std::min(start, jump.takeoff_frame);
    jump.end_frame = std::max(end, jump.landing_frame);
  }
  ShiftBoundaries(model, features, &r);
  r.message = "recognised " + std::to_string(r.jumps.size()) + " jumps";
  return r;
}

Recognition RecognizeOffline(const RecognizerModel& model, const FeatureSeries& features,
                             const RecognizerOptions& options) {
  options.Check();
  const Eigen::MatrixXd e = EmissionLogLikelihoods(model, features);
  const ViterbiResult path = Viterbi(BuildNetwork(model, features.fps), e);
  if (path.states.empty()) {
    Recognition r;
    r.phases.assign(features.size(), Phase::kOther);
    r.states.assign(features.size(), -1);
    r.message = "no state sequence fits";
    return r;
  }
  const std::vector<bool> is_flight = FlightStates(model);
  std::vector<Flight> flights;
  const int frames = features.size();
  for (int t = 0; t < frames;) {
    if (!is_flight[path.states[t]]) {
      ++t;
      continue;
    }
    int end = t;
    while (end + 1 < frames && is_flight[path.states[end + 1]]) ++end;
    flights.push_back({t - 1, end + 1});
    t = end + 1;
  }
  return RecognizeWithFlights(model, features, flights, options);
}

OnlineRecognizer::OnlineRecognizer(const RecognizerModel& model, double fps, int lag_frames)
    : model_(model),
      decoder_(BuildNetwork(model, fps), lag_frames),
      emission_(model.states.size()),
      standardised_(kNumFeatures) {}

OnlineRecognizer::Decision OnlineRecognizer::Make(int frame, int state) const {
  Decision d;
  d.frame = frame;
  d.state = state;
  d.phase = model_.states[state].phase;
  d.chain = model_.states[state].chain;
  return d;
}

std::optional<OnlineRecognizer::Decision> OnlineRecognizer::Update(
    const Eigen::Ref<const Eigen::VectorXd>& features, bool valid) {
  if (valid) {
    standardised_ = (features - model_.feature_mean).cwiseQuotient(model_.feature_scale);
    const double cap = model_.EmissionCap();
    for (size_t i = 0; i < model_.states.size(); ++i) {
      emission_(i) = model_.states[i].emission.LogLikelihood(standardised_, cap);
    }
  } else {
    emission_.setZero();
  }
  const std::optional<int> state = decoder_.Update(emission_);
  ++frames_;
  if (!state) return std::nullopt;
  return Make(frames_ - 1 - decoder_.lag(), *state);
}

std::vector<OnlineRecognizer::Decision> OnlineRecognizer::Finish() {
  const std::vector<int> states = decoder_.Finish();
  std::vector<Decision> out;
  const int first = frames_ - static_cast<int>(states.size());
  for (size_t k = 0; k < states.size(); ++k)
    out.push_back(Make(first + static_cast<int>(k), states[k]));
  frames_ = 0;
  return out;
}

}  // namespace takeoff::recognize
