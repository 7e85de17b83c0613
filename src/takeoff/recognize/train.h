#pragma once

// Supervised training of the recognizer from labelled sequences (synthetic
// truth or any annotated poses): every frame's phase and every jump's skill
// are known, so each state's frames are known too and its mixture and mean
// duration are estimated directly (a phase run is cut into the states of its
// sub-model by equal time). Deterministic: the same sequences in the same
// order give the same model, bit for bit.

#include <cstdint>
#include <string>
#include <vector>

#include "takeoff/biomech/phases.h"
#include "takeoff/motion/body_sample.h"
#include "takeoff/recognize/features.h"
#include "takeoff/recognize/model.h"

namespace takeoff::recognize {

// One labelled jump of a sequence (frames of its series).
struct LabelledJump {
  std::string skill;  // formats.md name; "unknown" for a movement that is none of the skills
  int start_frame = 0, takeoff_frame = 0, landing_frame = 0, end_frame = 0;
};

// One labelled sequence.
struct LabelledSequence {
  std::string name;           // for messages
  BodySeries series;          // the poses
  std::vector<Phase> phases;  // one per frame
  std::vector<LabelledJump> jumps;
  // The poses are a tracker's (labels from the truth): the unknown test's
  // thresholds are learned for each kind of pose separately (TrainingOptions).
  bool tracked = false;
};

// Options of TrainRecognizer().
struct TrainingOptions {
  FeatureOptions features;
  int crouch_states = 3;         // states of the crouch sub-model; >= 1
  int takeoff_states = 2;        // >= 1
  int flight_states = 3;         // per skill, before any hand support; >= 1
  int landing_states = 4;        // >= 1
  int components = 3;            // mixture components of a phase state; >= 1
  int flight_components = 2;     // of a skill's flight state; >= 1
  int generic_components = 4;    // of a generic flight state; >= 1
  double variance_floor = 0.05;  // standardised units²; > 0
  int min_class_jumps = 3;       // a class with fewer training jumps gets no chain; >= 1
  // The unknown test's thresholds are these quantiles of the training jumps'
  // own per-frame scores (so about this fraction of training jumps would fail),
  // taken over the truth's jumps and over the tracked ones separately, the
  // lower of the two (the far more numerous truth jumps would otherwise set
  // a threshold that the tracker's noisier flights fall below).
  double ratio_quantile = 0.005;    // in [0, 1)
  double novelty_quantile = 0.005;  // in [0, 1)
  double threshold_margin = 1.0;    // subtracted from both thresholds, per frame; >= 0
  // The model's robust emissions (RecognizerModel::emission_max_z): a
  // feature counts at most this many standard deviations off; 0: plain
  // densities. >= 0.
  double emission_max_z = 3.0;
  // Augmentation for poses that are not exact (a tracker's): each sequence
  // is also used with Gaussian noise of each of these standard deviations,
  // metres, added to every keypoint and the COM (seeded: deterministic).
  std::vector<double> augment_noise_m = {0.01, 0.02, 0.04};
  uint32_t random_seed = 1;  // of the augmentation noise
  // Learn RecognizerModel::start_shift_s and end_shift_s: the median error of
  // the decoded start and end over the training jumps, from the tracked
  // sequences when there are any (the poses the recognizer is run on), else
  // from all.
  bool learn_boundary_shift = true;
  void Check() const;        // throws InvalidOptions naming the field
};

// Summary of TrainRecognizer().
struct TrainingSummary {
  int sequences = 0;
  int frames = 0;
  int jumps = 0;
  std::vector<std::pair<std::string, int>> jumps_per_class;
  std::string message;
};

// Trains the model. Throws InvalidOptions on bad options and InputError when
// the sequences hold no jump of any skill or a phase has no frame.
RecognizerModel TrainRecognizer(const std::vector<LabelledSequence>& sequences,
                                const TrainingOptions& options, TrainingSummary* summary = nullptr);

}  // namespace takeoff::recognize
