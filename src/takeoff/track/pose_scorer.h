#pragma once

// How well a pose explains one frame: the tracker's observation model, as a
// fixed-length vector of residuals r (cost = sum r^2) that both the particle
// weights (exp(-beta cost)) and the local minimisation (Levenberg-Marquardt on
// the same residuals) use. Terms, each a residual per sample:
//
//   inside   model in the silhouette: points spread over every projected
//            segment, the silhouette's outside distance transform there;
//   cover    silhouette covered by the model: a fixed grid of silhouette
//            pixels, each one's distance to the nearest projected segment
//            (to the body smeared over the exposure when it moves fast, so
//            a blurred limb is not pulled back to where it was);
//   edge     the paper's edge error (Equation 2): on each segment's outline,
//            1 - (normalised gradient magnitude x |cos| of the angle between
//            the image gradient and the outline's normal);
//   region   the paper's region error (Equation 3) against the clone
//            body's texture (body_appearance.h), once frames have shown it:
//            at each cover sample, the colour of the front-most segment
//            there (its ring along the spine) against the pixel's colour,
//            weighted by how often that ring has been seen and clamped
//            (a limb in front of the trunk, skin against a shirt, is where
//            the silhouette and the edges say least);
//   cue      when a learned keypoint detector ran on the frame
//            (keypoint_evidence.h): each model joint's distance to the
//            nearest of that joint's candidates, in units of the detector's
//            precision, Cauchy-robust (heavy-tailed: a detector that is
//            wrong cannot pull harder than at a few sigma) and weighted by the
//            detector's score, so an unsure detector leaves the decision to
//            the silhouette and edges; a left/right pair the detector
//            swapped costs only a fixed penalty (detectors often confuse the
//            sides; which limb is which is the body model's to decide);
//   priors   the joints' Gaussian equilibria (skeleton.h), the motion prior
//            (distance from the predicted pose in units of the process
//            noise), feet and hands above the floor, and the lowest of them
//            drawn to it by a heavy-tailed (Cauchy) pull: firm within a few
//            centimetres (a standing body is on the floor, which ties its
//            depth along the viewing ray), growing only logarithmically
//            beyond, so a flight is not pulled down hard.
//
// Distances are clamped (a far miss costs no more than a near one, so one
// wrong limb does not swamp the rest). Everything is fixed-size: scoring
// allocates nothing.

#include <array>
#include <cmath>

#include <opencv2/core.hpp>

#include "takeoff/body/kinematics.h"
#include "takeoff/geom/camera.h"
#include "takeoff/track/body_appearance.h"
#include "takeoff/track/body_outline.h"
#include "takeoff/track/keypoint_evidence.h"
#include "takeoff/vision/evidence.h"

namespace takeoff::track {

// Weights and scales of the observation model.
struct ScoringOptions {
  float clamp_px = 10.0f;         // distances beyond count as this, pixels, > 0
  float inside_sigma_px = 2.0f;   // scale of the inside term, pixels, > 0
  float cover_sigma_px = 2.0f;    // scale of the cover term, pixels, > 0
  float cover_tolerance_px = 1.0f;  // silhouette this close to the model counts as covered, >= 0
  float edge_weight = 0.5f;       // weight of one edge residual, >= 0
  float edge_gradient = 0.15f;    // gradient magnitude counted as a full edge, > 0
  int cover_samples = 160;        // silhouette pixels sampled per frame, 16..kMaxCoverSamples
  double equilibrium_weight = 1.0;  // weight of the joint equilibria, >= 0
  // Extra factor on the equilibria of the DOFs that leave the sagittal plane
  // (abductions, rotations, lateral flexions), >= 0: one camera sees them worst.
  double off_sagittal_weight = 4.0;
  double floor_sigma_m = 0.01;    // feet or hands below the floor, metres, > 0
  double support_sigma_m = 0.03;  // lowest foot or hand point above the floor: scale of the pull, metres, > 0
  double support_weight = 25.0;   // its cost is weight * log(1 + (height / sigma)^2), >= 0
  double min_head_height_m = 0.3; // head centre below this height is penalised, metres, >= 0
  float shutter = 0.5f;           // exposure as a fraction of the frame time, for the smear, [0, 1]
  float region_weight = 0.05f;    // weight of one region residual at full accuracy, >= 0
  float region_sigma = 0.1f;      // colour difference of one sigma (RegionColour units), > 0
  float region_clamp = 3.0f;      // differences beyond this many sigma count as this, > 0
  float region_accuracy = 10.0f;  // observations of a ring that give it full accuracy, > 0
  float cue_weight = 30.0f;       // weight of one detected joint at full score, >= 0
  float cue_sigma_px = 4.0f;      // detector precision, pixels (at least one heatmap cell), > 0
  float cue_clamp = 3.0f;         // beyond this many sigma a joint's cost grows only logarithmically, > 0
  float cue_min_score = 0.2f;     // joints the detector scores below this are ignored, [0, 1]
  float cue_swap_penalty = 1.5f;  // cost of a limb whose detected sides are swapped, sigma^2 units, >= 0
  void Check() const;             // throws InvalidOptions naming the field
};

// The cue term's robust cost of a residual of `r2` squared sigmas:
// quadratic within a few sigma, clamp^2 log(1 + r2 / clamp^2) (Cauchy)
// beyond. Whatever else reads the detector (the start's FaceCost) weighs it
// the same way.
template <typename T>
T CueRobustCost(T r2, T clamp) {
  const T clamp2 = clamp * clamp;
  return clamp2 * std::log1p(r2 / clamp2);
}

// Samples per segment along the spine and across it (inside term).
inline constexpr int kInsideAlong = 4;
inline constexpr int kInsideAcross = 3;
// Outline samples per segment side (edge term).
inline constexpr int kEdgeAlong = 3;
inline constexpr int kMaxCoverSamples = 256;
inline constexpr int kNumFloorResiduals = 8;  // 4 foot and 2 hand points below the floor,
                                              // the lowest above it, the head too low
inline constexpr int kMaxResiduals = kNumSegments * (kInsideAlong * kInsideAcross + 2 * kEdgeAlong) +
                                     2 * kMaxCoverSamples + kNumCueJoints + kNumJointDofs + kNumPoseDofs +
                                     kNumFloorResiduals;

// One frame's evidence as the scorer reads it. Prepare() once per frame.
class FrameTarget {
 public:
  // Keeps references to `evidence`'s images (which must outlive the target's
  // use) and picks up to `max_samples` silhouette pixels on a regular grid
  // over its bounding box. No allocation.
  void Prepare(const vision::Evidence& evidence, int max_samples);

  const cv::Mat& distance_outside() const { return *distance_outside_; }
  const cv::Mat& gradient_magnitude() const { return *gradient_magnitude_; }
  const cv::Mat& gradient_orientation() const { return *gradient_orientation_; }
  int num_cover_samples() const { return num_samples_; }
  const Eigen::Vector2f& cover_sample(int i) const { return samples_[i]; }
  // The image's colour there (RegionColour).
  const Eigen::Vector3f& cover_colour(int i) const { return colours_[i]; }
  // Silhouette area, pixels.
  int silhouette_area() const { return area_; }
  // The detector's view of this frame (must outlive the target's use), or
  // nullptr for none. Prepare() clears it.
  void SetKeypoints(const KeypointEvidence* keypoints) { keypoints_ = keypoints; }
  const KeypointEvidence* keypoints() const { return keypoints_; }
  // The clone body's learned texture for the region term (must outlive the
  // target's use), or nullptr for no region term. Prepare() clears it.
  void SetAppearance(const BodyAppearance* appearance) { appearance_ = appearance; }
  const BodyAppearance* appearance() const { return appearance_; }

 private:
  const cv::Mat* distance_outside_ = nullptr;
  const cv::Mat* gradient_magnitude_ = nullptr;
  const cv::Mat* gradient_orientation_ = nullptr;
  const KeypointEvidence* keypoints_ = nullptr;
  const BodyAppearance* appearance_ = nullptr;
  std::array<Eigen::Vector2f, kMaxCoverSamples> samples_;
  std::array<Eigen::Vector3f, kMaxCoverSamples> colours_;
  int num_samples_ = 0;
  int area_ = 0;
};

// What the pose is expected to be from the motion so far.
struct MotionPrior {
  Pose predicted;                          // the process model's prediction
  PoseVector sigma = PoseVector::Ones();   // its uncertainty per step entry (> 0)
  PoseVector velocity = PoseVector::Zero();  // expected step per frame (smears fast motion)
  bool active = false;  // false: no motion prior term (its residuals are zero)
};

// How a pose fits, besides its cost.
struct FitQuality {
  double cost = 0;             // sum of squared residuals
  double inside_fraction = 0;  // model samples within 2 px of the silhouette
  double cover_fraction = 0;   // silhouette samples within 2 px of the model
  double cue_cost = 0;         // the cue term's share of the cost
};

// Scores poses against frames for one athlete seen by one camera. Immutable;
// safe to share between threads.
class PoseScorer {
 public:
  PoseScorer(const Skeleton& skeleton, const BodySolids& solids, const Camera& camera,
             const ScoringOptions& options);

  // Number of residuals for `target` (the same for every pose).
  int NumResiduals(const FrameTarget& target) const;
  // Fills residuals[0 .. NumResiduals) for `pose`; returns the cost.
  // `quality` is filled when given.
  double Residuals(const Pose& pose, const FrameTarget& target, const MotionPrior& prior,
                   double* residuals, FitQuality* quality = nullptr) const;
  // The cost alone.
  double Cost(const Pose& pose, const FrameTarget& target, const MotionPrior& prior) const;
  // Teaches `appearance` the colours of `pose` in `target`'s frame: each
  // cover sample well inside a segment's outline (and in front of any other
  // there) is one observation of that segment's ring. No allocation.
  void Observe(const Pose& pose, const FrameTarget& target, float memory, BodyAppearance* appearance) const;

  const Skeleton& skeleton() const { return skeleton_; }
  const Camera& camera() const { return camera_; }
  const BodySolids& solids() const { return solids_; }
  const ScoringOptions& options() const { return options_; }

 private:
  // Where each cue joint sits on the body model.
  struct CueJointPoint {
    Segment segment = Segment::kLowerTrunk;
    Eigen::Vector3d in_segment = Eigen::Vector3d::Zero();
  };
  void CueResiduals(const SegmentPoses& world_from_segment, const KeypointEvidence* keypoints,
                    double* residuals) const;

  std::array<CueJointPoint, kNumCueJoints> cue_points_;
  std::array<double, kNumJointDofs> equilibrium_scale_;  // sqrt of each DOF's weight / its spread
  Skeleton skeleton_;
  BodySolids solids_;
  Camera camera_;
  ScoringOptions options_;
};

}  // namespace takeoff::track
