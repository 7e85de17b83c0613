#pragma once

// Automatic initialisation (the paper's "Automated initialisation"): from
// the silhouette of an upright athlete, where they stand, how tall they are,
// where the camera is when camera.json gives no pose, and the starting pose.

#include <optional>

#include <opencv2/core.hpp>

#include "takeoff/body/skeleton.h"
#include "takeoff/geom/camera.h"
#include "takeoff/track/local_fit.h"

namespace takeoff::track {

// The floor point (z = 0) seen at `pixel`; nullopt when that ray misses the floor.
std::optional<Eigen::Vector3d> FloorPoint(const Camera& camera, const Eigen::Vector2d& pixel);

// Stature of an upright athlete whose silhouette box is `box`: the height
// of the vertical line above the floor point below the box's bottom centre
// that reaches the box's top. nullopt when the feet do not meet the floor.
std::optional<double> StatureFromBox(const Camera& camera, const cv::Rect& box);

// The camera pose (no yaw; the world frame follows the camera) that makes an
// upright athlete of `stature` fill `box`, assuming a level camera
// (pitch 0, roll 0): its height follows from where the feet are below the
// principal point. nullopt when the box is degenerate.
std::optional<CameraPose> CameraPoseFromBox(const CameraIntrinsics& intrinsics, const cv::Rect& box,
                                            double stature);

// Candidate starting poses of an athlete standing in `box`: upright at the
// floor point below the box, facing each of `num_headings` directions,
// each fitted to `target` with the local minimisation. Sorted by cost, best first.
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
