#pragma once

// The paper's particle filter, one hypothesis of the athlete's motion:
// Condensation sampling (cumulative weights; particle i is the smallest with
// c(i) >= r) with a constant-velocity process model (plus gravity on the
// root while the body is off the floor), annealed layers whose sharpness is
// chosen so that a fixed share of the particles survives (Deutscher et al.),
// partitioned sampling (root and trunk, then legs, then arms, then head), an
// elite particle (the best one is carried through every frame untouched by
// noise, so the filter never loses the pose it had), the
// hard joint limits, and a local minimisation (local_fit.h) of the best
// particle in every frame. Forward smoothing: every particle remembers its
// parent, so the estimate of frame t is the weighted mean, at t, of the
// trajectories that survive to t + lag; only lag + 1 particle sets are kept.
//
// Deterministic: the random numbers of particle i in round k of frame t come
// from (seed, t, k, i) alone, so 1 thread and 2 give the same result.

#include <cstdint>
#include <vector>

#include "takeoff/track/cue_proposal.h"
#include "takeoff/track/local_fit.h"
#include "takeoff/track/pose_scorer.h"

namespace takeoff::track {

// Sampling and smoothing settings.
struct ParticleFilterOptions {
  int num_particles = 120;   // >= 8
  int num_layers = 1;        // annealed refinement layers after the prediction, >= 0
  double survival = 0.5;     // share of particles a layer keeps (effective sample size), (0, 1)
  int lag = 5;               // smoothing lag, frames, >= 0
  int history = 0;           // particle sets kept for Smoothed(), >= lag + 1 (0: lag + 1)
  uint64_t seed = 1;
  int num_threads = 0;       // <= 0: all cores
  // Process noise per frame at 30 fps (scaled by sqrt(30 / fps) otherwise).
  double position_noise_m = 0.03;
  double depth_noise_share = 0.4;  // of it along world y (the camera's depth), (0, 1]:
                                   // depth is what a silhouette shows least
  double rotation_noise_rad = 0.05;
  double airborne_rotation_factor = 3.0;  // rotation noise off the floor, x, >= 1
  double trunk_noise_rad = 0.05;
  double limb_noise_rad = 0.07;
  double velocity_damping = 0.9;  // share of the velocity carried into the next step, [0, 1]
  double velocity_gain = 0.5;     // velocity += gain (last step - velocity), (0, 1]
  double prior_sigmas = 2.5;      // motion prior width in process-noise units, > 0
  LocalFitOptions fit;
  // Every this many particles one (not the elite) has its limbs re-aimed at
  // the keypoint detector's joints after the prediction (cue_proposal.h),
  // when the frame has detections; 0: none.
  int cue_proposal_every = 4;
  CueProposalOptions cue_proposal;
  // Every this many frames the best particle's two mirror images (the poses
  // one camera confuses with it, pose_space.h's MirroredPose) are fitted
  // locally; one that explains the frame better by more than
  // `mirror_margin` of the cost takes the place of the worse half of the
  // particles. 0: never.
  int mirror_every = 3;
  double mirror_margin = 0.15;
  // The region term (pose_scorer.h): the clone body's texture, learned from
  // the frames whose best particle has at least `region_min_fit` of its
  // samples inside the silhouette and of the silhouette's covered, as a
  // running mean over about `region_memory` observations of a ring. Off by
  // default: on the synthetic clips it measured worse (docs/tracking.md).
  bool region = false;
  float region_memory = 30.0f;
  double region_min_fit = 0.85;
  void Check() const;  // throws InvalidOptions naming the field
};

// The estimate for one frame.
struct FilterEstimate {
  Pose pose;            // weighted mean of the surviving trajectories at that frame
  FitQuality quality;   // of the best particle when the frame was filtered
};

// One hypothesis tracked through the frames. Not copyable (large buffers).
class ParticleFilter {
 public:
  ParticleFilter(const PoseScorer& scorer, const ParticleFilterOptions& options, double fps);
  ParticleFilter(const ParticleFilter&) = delete;
  ParticleFilter& operator=(const ParticleFilter&) = delete;

  // Starts from `pose` (at rest), particles spread by the process noise.
  void Reset(const Pose& pose);
  // Filters frame `frame` (strictly increasing between Resets). `target`'s
  // appearance is replaced by the texture this filter has learned.
  void Step(int64_t frame, const FrameTarget& target);

  // Frames filtered since Reset.
  int64_t num_steps() const { return steps_; }
  // The best particle of the last step and how it fits.
  const Pose& best_pose() const { return best_pose_; }
  const FitQuality& best_quality() const { return best_quality_; }
  // The smoothed estimate of the frame filtered `frames_back` steps ago
  // (0 = the last; at most min(history - 1, num_steps() - 1)).
  FilterEstimate Smoothed(int frames_back) const;
  // Sum of the best costs since Reset (to compare hypotheses).
  double total_cost() const { return total_cost_; }

 private:
  struct Particle {
    Pose pose;
    PoseVector velocity = PoseVector::Zero();  // step per frame
    double cost = 0;
    int parent = 0;  // index in the previous frame's set
    bool parent_mirrored = false;  // a mirror image (TryMirrors): its previous pose is mirror_parent_
  };
  struct Generation {
    std::vector<Pose> poses;
    std::vector<int> parents;
    FitQuality quality;
  };

  void Predict(int64_t frame);
  void ProposeFromCue(const FrameTarget& target);
  void TryMirrors(const FrameTarget& target);
  void Perturb(int64_t frame, int round, int first, int count, double scale);
  void Weigh(const FrameTarget& target);
  void Resample(int64_t frame, int round);
  MotionPrior PriorFor(const Particle& particle) const;
  const Pose& ParentOf(const Particle& particle) const {
    return particle.parent_mirrored ? mirror_parent_ : parents_[particle.parent];
  }

  const PoseScorer& scorer_;
  PoseScorer side_blind_scorer_;  // scorer_ with a swapped detector pair costing nothing
  ParticleFilterOptions options_;
  double noise_scale_ = 1;
  PoseVector noise_;      // process noise per step entry
  std::vector<Particle> particles_;
  std::vector<Particle> scratch_;
  std::vector<Pose> parents_;  // each particle's pose in the previous frame (for the prior)
  std::vector<double> weights_;
  std::vector<double> cumulative_;
  std::vector<Generation> history_;  // ring of lag + 1 generations
  std::vector<LocalFitWorkspace> fit_workspaces_;
  std::vector<int> mirror_order_;  // scratch of TryMirrors
  Pose mirror_parent_;             // the mirror image of its source's previous pose
  int64_t steps_ = 0;
  int64_t frame_ = 0;
  const FrameTarget* target_ = nullptr;
  FrameTarget scored_target_;   // the frame with appearance_ set on it (region term only)
  BodyAppearance appearance_;   // the clone body's texture, learned since Reset
  Pose best_pose_;
  FitQuality best_quality_;
  double total_cost_ = 0;
};

}  // namespace takeoff::track
