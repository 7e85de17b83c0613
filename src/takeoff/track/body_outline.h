#pragma once

// The tracker's fast view of the clone body: each segment as a tapered
// elliptic cylinder (its spine with the half-width and half-depth of its
// cross-section at both ends), projected into the image as a 2D capsule whose
// radius is the silhouette half-width of that cylinder seen from the camera.
// Scoring a pose is then a few hundred look-ups of sample points in distance
// transforms, not a rendering (docs/tracking.md).

#include <array>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "takeoff/body/anthropometry.h"
#include "takeoff/body/kinematics.h"
#include "takeoff/body/skeleton.h"
#include "takeoff/geom/camera.h"

namespace takeoff::track {

// One segment's solid, in its segment frame.
struct SegmentSolid {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // proximal end of the spine
  Eigen::Vector3d end = Eigen::Vector3d::Zero();    // distal end of the spine
  Eigen::Vector3d width_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d depth_axis = Eigen::Vector3d::UnitY();
  double half_width[2] = {0, 0};  // at start, end; metres
  double half_depth[2] = {0, 0};  // at start, end; metres
};

// The 18 solids of one athlete.
using BodySolids = std::array<SegmentSolid, kNumSegments>;

// Solids from the skeleton and the segment shapes (DefaultSegmentShapes).
BodySolids MakeBodySolids(const Skeleton& skeleton, const std::array<SegmentShape, kNumSegments>& shapes);

// Multiplies every half-width and half-depth by `scale` (> 0).
void ScaleRadii(double scale, BodySolids* solids);

// One segment in the image: the projected spine and the half-widths there.
struct ImageCapsule {
  Eigen::Vector2f a = Eigen::Vector2f::Zero();  // projected spine start, formats.md pixels
  Eigen::Vector2f b = Eigen::Vector2f::Zero();  // projected spine end
  float radius_a = 0;                           // half-width at a, pixels
  float radius_b = 0;                           // half-width at b, pixels
  bool visible = false;                         // both ends in front of the camera
  float depth_a = 0;                            // camera depth of the spine start, metres
  float depth_b = 0;                            // and of its end
};

// The projected body.
using ImageCapsules = std::array<ImageCapsule, kNumSegments>;

// Projects every solid of a posed body. The radius at each end is the
// half-width, perpendicular to the line of sight, of that end's elliptic
// cross-section, scaled by focal length over depth. No allocation.
void ProjectSolids(const Camera& camera, const BodySolids& solids,
                   const SegmentPoses& world_from_segment, ImageCapsules* capsules);

// Draws the union of the visible capsules into `mask` (CV_8UC1, 255 inside):
// the model's own silhouette, for overlays, tests and benchmarks.
void DrawCapsules(const ImageCapsules& capsules, cv::Mat* mask);

}  // namespace takeoff::track
