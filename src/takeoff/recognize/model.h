#pragma once

// The trained hierarchical HMM of the recognizer and its file.
//
// Lower level: phase sub-models, each a short left-to-right chain of states
// with Gaussian-mixture emissions: stand, approach (one state each), crouch,
// takeoff, landing (a few states each), shared by every skill. Upper level:
// one flight chain per class (the skills of docs/formats.md that the
// training data hold, plus `unknown` when it held jumps that are none of
// them): left-to-right flight states specific to that skill (tuck, pike,
// straddle, split, layout, twist...), with a hand-support state ("other")
// and a second flight for skills that land on the hands in between
// (flic_flac). A generic flight chain, trained on every jump, is the
// background of the likelihood-ratio test that turns a poor fit into
// `unknown` instead of a forced guess.
//
// Every state has a mean duration in seconds, so one model serves any frame
// rate: the transition probabilities are made for the fps at hand
// (BuildNetwork()). Features are standardised with the training set's mean
// and scale before the emissions are evaluated.
//
// File: JSON, "format": "takeoff-recognizer", version 1 (docs/recognition.md).

#include <Eigen/Core>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "takeoff/biomech/phases.h"
#include "takeoff/recognize/features.h"
#include "takeoff/recognize/gmm.h"
#include "takeoff/recognize/hmm.h"

namespace takeoff::recognize {

// Index of the generic (background) chain in RecognizerModel::chains' owner field.
inline constexpr int kSharedState = -1;

// One state of the network.
struct ModelState {
  Phase phase = Phase::kStand;   // the phase the state reports
  int chain = kSharedState;      // index into RecognizerModel::chains, or kSharedState
  double mean_duration_s = 0.1;  // expected time spent in the state; > 0
  DiagonalGmm emission;          // over standardised features
};

// Expected joint-angle velocities of one (phase, class): the motion prior
// for the tracker (motion_prior.h).
struct PhaseMotionStats {
  Phase phase = Phase::kStand;
  int chain = kSharedState;        // class index, or kSharedState for all classes together
  std::vector<double> mean_rad_s;  // per reported angle (body/joint_angles.h order)
  std::vector<double> std_rad_s;
  int frames = 0;  // training frames behind the figures
};

// A flight chain: the states of one class, in order.
struct FlightChain {
  std::string name;         // skill name (formats.md), "unknown", or "generic"
  std::vector<int> states;  // indices into RecognizerModel::states
};

// The whole trained model.
struct RecognizerModel {
  Eigen::VectorXd feature_mean;   // kNumFeatures
  Eigen::VectorXd feature_scale;  // kNumFeatures, > 0
  FeatureOptions features;        // as used in training
  std::vector<ModelState> states;
  int stand = 0, approach = 1;                // shared ground states
  std::vector<int> crouch, takeoff, landing;  // shared phase chains, in order
  std::vector<FlightChain> chains;            // one per class; the last is "generic"
  // Unknown test, learned from the training jumps: a jump whose best class
  // fits its flight worse than the generic chain by more than
  // `ratio_threshold` per frame, or whose flight the generic chain explains
  // worse than `novelty_threshold` per frame, is unknown.
  double ratio_threshold = -1.0;
  double novelty_threshold = -50.0;
  // Robust emissions: each standardised feature counts at most this many
  // of its state's standard deviations away from a component's mean
  // (DiagonalGmm::LogLikelihood's max_sq_distance is its square); 0: plain
  // densities (files without the field).
  double emission_max_z = 0.0;
  // DiagonalGmm::LogLikelihood's cap for this model.
  double EmissionCap() const {
    return emission_max_z > 0.0 ? emission_max_z * emission_max_z
                                : std::numeric_limits<double>::infinity();
  }
  // Learned corrections of a decoded jump's start and end, seconds (added):
  // the median of truth minus decoded over the training jumps (the tracked
  // ones when there are any). The last landing frames and the first crouch
  // frames look like standing, so the decoded boundaries are biased; 0 in
  // files without the field.
  double start_shift_s = 0.0;
  double end_shift_s = 0.0;
  std::vector<PhaseMotionStats> motion_stats;
  std::string training_note;  // what it was trained on (free text)

  // Index of the generic chain (the last).
  int generic() const { return static_cast<int>(chains.size()) - 1; }
  // Index of the chain called `name`, or -1.
  int ChainIndex(std::string_view name) const;
  // Standardised features of one frame.
  Eigen::VectorXd Standardise(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    return (x - feature_mean).cwiseQuotient(feature_scale);
  }
};

// The decoding network at `fps`: every state of the model, stay
// probabilities 1 - 1/(duration·fps) (at most 0.98), ground → crouch →
// takeoff → every flight chain → landing → ground. Throws InvalidOptions when
// fps <= 0.
MarkovChain BuildNetwork(const RecognizerModel& model, double fps);

// The single chain of one class's flight states (left to right, entered at
// its first state) at `fps`.
MarkovChain BuildFlightChain(const RecognizerModel& model, int chain, double fps);

// Model file text (deterministic: the same model gives the same bytes).
std::string ModelToJson(const RecognizerModel& model);

// Parses a model file; `label` starts every message. Throws InputError.
RecognizerModel ModelFromJson(std::string_view text, const std::string& label);

// The model shipped in data/models/recognizer.json, built into the library;
// nullptr when the library was built without one.
const RecognizerModel* ShippedModel();

}  // namespace takeoff::recognize
