#pragma once

// Automatic initialisation (the paper's "Automated initialisation"): from
// the silhouette of an upright athlete, where they stand, how tall they are,
// where the camera is when camera.json gives no pose, and the starting pose.

#include <optional>

#include <opencv2/core.hpp>

#include "takeoff/body/skeleton.h"
#include "takeoff/geom/camera.h"
#include "takeoff/track/keypoint_evidence.h"
#include "takeoff/track/local_fit.h"

namespace takeoff::track {

// The floor point (z = 0) seen at `pixel`; nullopt when that ray misses the floor.
std::optional<Eigen::Vector3d> FloorPoint(const Camera& camera, const Eigen::Vector2d& pixel);

// Stature of an upright athlete whose silhouette box is `box`: the height
// of the vertical line above the floor point below the box's bottom centre
// that reaches the box's top. nullopt when the feet do not meet the floor.
std::optional<double> StatureFromBox(const Camera& camera, const cv::Rect& box);

// Height of the camera assumed when the athlete's feet are seen at or above
// the horizon of a level camera: they stand on something above the floor
// (a box, a platform, a bank), and the floor's own height is not in the
// picture. An adult's eye level, where a hand-held phone or an extended
// tripod puts the lens.
inline constexpr double kDefaultCameraHeightM = 1.5;

// The camera pose (no yaw; the world frame follows the camera) that makes an
// upright athlete of `stature` fill `box`, assuming a level camera
// (pitch 0, roll 0): its height follows from where the feet are below the
// principal point. Feet at or above the principal point cannot stand on the
// floor of a level camera: the camera is then kDefaultCameraHeightM above
// the floor and the athlete stands on a support above it (SupportPoint).
// nullopt when the box is degenerate.
std::optional<CameraPose> CameraPoseFromBox(const CameraIntrinsics& intrinsics, const cv::Rect& box,
                                            double stature);

// Where an upright athlete of `stature` whose silhouette box is `box` has
// their feet: the floor point below the box's bottom centre, unless the ray
// there misses the floor or the box, measured at that floor point, is taller
// than kMaxReachOfStature × `stature` (no standing body, arms overhead
// included, reaches that: the body is nearer than the floor point, on a
// support or in the air). Then the point on the same ray at the depth where
// a vertical of `stature` fills the box, above the floor. nullopt when
// neither exists (a degenerate box, a body behind the camera).
inline constexpr double kMaxReachOfStature = 1.4;
std::optional<Eigen::Vector3d> SupportPoint(const Camera& camera, const cv::Rect& box, double stature);

// Whether a detector's keypoints (may be null) allow an upright start: true
// when there is no detector or it saw nothing at all (the silhouette alone
// decides then), or when it is sure (score >= 0.3) of a shoulder and a hip
// (a person is there) and the shoulders, hips and ankles it places (score
// >= 0.1: MoveNet scores small or dark feet low even where it puts them
// right) are in standing order: shoulders above hips, ankles below the hips
// by at least half the shoulder-to-hip drop (a standing or jumping-jacks
// body has them about 1.6 drops below, a deep squat about one). False on a
// body it is unsure of (a blurred tumble) or sees clearly not upright (a
// tuck, a pike, upside down, lying): an upright start there is a wrong one.
bool DetectorAllowsUprightStart(const KeypointEvidence* keypoints);

// How far a detector puts the nose ahead of the ears in a profile, and half
// the span between the ears seen frontally, as shares of the stature.
// MoveNet's, measured on the dev set's side and back views at frame 0
// (about 4 % and 8 % of the box height): the nose less far ahead than in a
// head's anatomy (6 %), the span about a head's width (9 %).
inline constexpr double kNoseAheadOfEars = 0.04;
inline constexpr double kHalfEarSpan = 0.04;

// What the detector's face (KeypointEvidence::face) says against the facing
// of `pose`, whose skeleton has `stature`: the silhouette cannot tell front
// from back, nor in a side view much of the heading about the vertical, but
// the face can. Two readings, each scored like a cue joint (the scorer's
// cue_weight × score, Cauchy-robust beyond cue_clamp σ, σ = max(cue_sigma_px,
// one heatmap cell)): the nose's image column ahead of the ears' mean
// (the side the athlete faces in the image) against the column offset of a
// point kNoseAheadOfEars × stature ahead of the pelvis (its forward made
// horizontal); and the left ear's column minus the right's (positive facing
// the camera, negative facing away) against that of two points
// kHalfEarSpan × stature to the pelvis' left and right. A reading whose
// points score below cue_min_score is left out. 0 without a detector or a
// face; it does not depend on the silhouette, and allocates nothing.
double FaceCost(const Camera& camera, double stature, const ScoringOptions& scoring,
                const KeypointEvidence* keypoints, const Pose& pose);

// Candidate starting poses of an athlete standing in `box`: upright at the
// SupportPoint of the box for the skeleton's stature, facing each of `num_headings` directions,
// each fitted to `target` with the local minimisation. Sorted by cost plus
// `face_weight` × FaceCost under the target's keypoints (none at 0), best
// first. None when the target's keypoints do not allow an upright start
// (DetectorAllowsUprightStart).
struct StartingPose {
  Pose pose;
  double cost = 0;       // the local fit's
  double face_cost = 0;  // face_weight × FaceCost of the fitted pose
  double heading = 0;    // radians, about world z, 0 = facing +y
};
std::vector<StartingPose> StartingPoses(const PoseScorer& scorer, const FrameTarget& target,
                                        const cv::Rect& box, int num_headings,
                                        const LocalFitOptions& fit, double face_weight = 0);

// The clone body's first adaptation to the athlete: the scale of every
// segment's cross-section (clothing, build) among `scales` whose best
// starting pose fits the silhouette best.
double FitRadiusScale(const Skeleton& skeleton, const BodySolids& solids, const Camera& camera,
                      const ScoringOptions& scoring, const FrameTarget& target, const cv::Rect& box,
                      const std::vector<double>& scales, int num_headings, const LocalFitOptions& fit);

}  // namespace takeoff::track
