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

// Candidate starting poses of an athlete standing in `box`: upright at the
// SupportPoint of the box for the skeleton's stature, facing each of `num_headings` directions,
// each fitted to `target` with the local minimisation. Sorted by cost, best
// first. None when the target's keypoints do not allow an upright start
// (DetectorAllowsUprightStart).
struct StartingPose {
  Pose pose;
  double cost = 0;
  double heading = 0;  // radians, about world z, 0 = facing +y
};
std::vector<StartingPose> StartingPoses(const PoseScorer& scorer, const FrameTarget& target,
                                        const cv::Rect& box, int num_headings,
                                        const LocalFitOptions& fit);

// The clone body's first adaptation to the athlete: the scale of every
// segment's cross-section (clothing, build) among `scales` whose best
// starting pose fits the silhouette best.
double FitRadiusScale(const Skeleton& skeleton, const BodySolids& solids, const Camera& camera,
                      const ScoringOptions& scoring, const FrameTarget& target, const cv::Rect& box,
                      const std::vector<double>& scales, int num_headings, const LocalFitOptions& fit);

}  // namespace takeoff::track
