#pragma once

// Decoding with the trained hierarchical HMM (model.h): the phase of every
// frame, the jumps, and each jump's skill with its confidence.
//
// RecognizeWithFlights() is what the pipeline uses: the flights are given
// (biomech's contact-based take-off and landing frames), the network is
// constrained so that exactly the frames strictly between a take-off frame
// and its landing frame are in a flight chain, and each jump's skill is the
// class whose flight chain explains those frames best (exact: with the
// boundaries fixed, the likelihood of the whole sequence factorises and
// only the flight part differs between classes). A jump is `unknown` when
// its best class fits worse than the generic chain (likelihood ratio per
// frame below the model's ratio_threshold) or when even the generic chain
// finds its flight unlike any training jump (novelty_threshold), or when the
// class that fits best is the trained `unknown` class itself. The classes
// are compared with the model's robust emissions (a feature far off costs
// a bounded amount, so one feature a tracker gets wrong does not decide the
// skill); the unknown test reads the plain densities, where a flight unlike
// every skill stays unlike them however many of its features are far off.
//
// RecognizeOffline() finds the flights itself (unconstrained Viterbi over
// the network) and then proceeds as above: any number of jumps in a long
// sequence. OnlineRecognizer decodes frame by frame with a bounded lag.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "takeoff/biomech/phases.h"
#include "takeoff/recognize/features.h"
#include "takeoff/recognize/hmm.h"
#include "takeoff/recognize/model.h"

namespace takeoff::recognize {

// Options of the recognizers.
struct RecognizerOptions {
  // Frames are not independent (features are smoothed over ~0.15 s): the
  // class posterior counts this many independent observations per second of
  // flight. > 0.
  double independent_frames_per_s = 10.0;
  bool unknown_test = true;  // apply the likelihood-ratio and novelty tests
  void Check() const;        // throws InvalidOptions naming the field
};

// A flight: the last frame on the floor before it and the first frame on the floor after it.
struct Flight {
  int takeoff_frame = 0;
  int landing_frame = 0;
};

// One recognised jump.
struct RecognizedJump {
  std::string skill = "unknown";  // formats.md name
  double confidence = 0.0;        // 0..1
  int chain = -1;                 // the chain its flight was decoded with (-1: none fitted)
  int start_frame = 0, takeoff_frame = 0, landing_frame = 0, end_frame = 0;
  double ratio_per_frame = 0.0;        // (best class - generic) log-likelihood per flight frame
  double novelty_per_frame = 0.0;      // generic log-likelihood per flight frame
  std::vector<double> log_likelihood;  // per chain (model.chains order), flight frames only
  // The same with plain densities (no robust cap: model.emission_max_z), which
  // the unknown test reads: how far off a feature is matters there.
  std::vector<double> plain_log_likelihood;
};

// Result of the recognizers.
struct Recognition {
  bool success = false;  // false when no frame had features or no path fitted
  std::string message;
  std::vector<Phase> phases;  // one per frame
  std::vector<int> states;    // model state per frame (-1 where undecided)
  std::vector<RecognizedJump> jumps;
};

// log p(features of frame t | state i): N × T; a frame without features has
// a column of zeros (uninformative). Robust scores with the model's cap
// (RecognizerModel::EmissionCap()), or with `max_sq_distance` (infinity:
// plain densities).
Eigen::MatrixXd EmissionLogLikelihoods(const RecognizerModel& model, const FeatureSeries& features);
Eigen::MatrixXd EmissionLogLikelihoods(const RecognizerModel& model, const FeatureSeries& features,
                                       double max_sq_distance);

// Log-likelihood of the frames [first, last] under each chain (model.chains
// order): entered at its first state, left from its last state after `last`.
std::vector<double> ScoreFlight(const RecognizerModel& model, const Eigen::MatrixXd& log_emission,
                                int first, int last, double fps);

// Skill and phases given the flights (in time order, not overlapping).
Recognition RecognizeWithFlights(const RecognizerModel& model, const FeatureSeries& features,
                                 const std::vector<Flight>& flights,
                                 const RecognizerOptions& options = {});

// Skill and phases of a whole sequence, flights found by the decoder.
Recognition RecognizeOffline(const RecognizerModel& model, const FeatureSeries& features,
                             const RecognizerOptions& options = {});

// Frame-by-frame decoding with a fixed lag: the phase and class of frame
// t - lag are decided at frame t (fixed-lag Viterbi over the network).
class OnlineRecognizer {
 public:
  // Decision about one frame.
  struct Decision {
    int frame = 0;
    Phase phase = Phase::kOther;
    int state = -1;
    int chain = kSharedState;  // the flight chain (class) when in flight
  };
  // Does not take ownership; `model` must outlive this object. lag >= 0 frames.
  OnlineRecognizer(const RecognizerModel& model, double fps, int lag_frames);
  // Adds the next frame's features (kNumFeatures entries; ignored when !valid).
  std::optional<Decision> Update(const Eigen::Ref<const Eigen::VectorXd>& features, bool valid);
  // Decides the frames still pending.
  std::vector<Decision> Finish();

 private:
  Decision Make(int frame, int state) const;
  const RecognizerModel& model_;
  FixedLagViterbi decoder_;
  Eigen::VectorXd emission_;
  Eigen::VectorXd standardised_;  // this frame's features, standardised (no allocation per frame)
  int frames_ = 0;
};

}  // namespace takeoff::recognize
