#pragma once

// The clone-body surface (paper, Figure 1): each segment is a rigid spine
// with surface points in cylindrical coordinates (d, theta, r) carrying a
// colour (h, s, i), an accuracy of radius a_r, an accuracy of colour a_hsi and
// an elasticity of radius e_r.
//
// Grid. Every segment has the same fixed grid of kNumRings x kNumSectors
// points, stored contiguously (segment-major, then ring, then sector):
//   d     = (ring + 0.5) / kNumRings   fraction of the spine, 0 = spine_start
//   theta = 2 pi sector / kNumSectors  from SegmentGeometry::width_axis
//                                      towards depth_axis
//   point_in_segment = spine_start + d (spine_end - spine_start)
//                      + r (cos(theta) width_axis + sin(theta) depth_axis)
// The radius varies around a cross-section (initially a superellipse from the
// segment's width and depth), so the surface follows the body, not a cylinder.
// Storage is allocated once at construction; updates never allocate.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "takeoff/body/anthropometry.h"
#include "takeoff/body/kinematics.h"
#include "takeoff/body/skeleton.h"

namespace takeoff {

// One surface point of the clone body.
struct SurfacePoint {
  double d = 0;      // position along the spine, fraction 0..1
  double theta = 0;  // angle around the spine, radians
  double r = 0;      // radius (distance from the spine), metres
  Eigen::Vector3d hsi = Eigen::Vector3d(0, 0, 0.5);  // hue (fraction of a turn, circular), saturation, intensity, each 0..1
  double a_r = 0;    // accuracy of radius: precision, 1/m^2
  double a_hsi = 0;  // accuracy of colour: precision, dimensionless
  double e_r = 0;    // elasticity of radius: largest move per observation, metres
  Eigen::Vector3d point_in_segment = Eigen::Vector3d::Zero();  // cached from (d, theta, r)
};

// The clone-body surface of one athlete.
class CloneBody {
 public:
  // Rings along each spine.
  static constexpr int kNumRings = 8;
  // Sectors around each spine.
  static constexpr int kNumSectors = 16;
  // Points per segment.
  static constexpr int kPointsPerSegment = kNumRings * kNumSectors;
  // Points in all.
  static constexpr int kNumPoints = kPointsPerSegment * kNumSegments;

  // Initial accuracies and elasticity.
  struct Options {
    double initial_radius_accuracy = 1.0 / (0.02 * 0.02);  // 1/m^2: 2 cm standard deviation
    double initial_colour_accuracy = 1.0;                  // low: any colour will do
    double max_accuracy = 1e8;                             // accuracies stop growing here
    double elasticity_fraction = 0.1;                      // e_r = fraction * r + elasticity_floor
    double elasticity_floor = 0.005;                       // metres
    // Throws InvalidOptions naming the field unless all are positive
    // (elasticity_fraction >= 0).
    void Check() const;
  };

  // Radii from `shapes` (DefaultSegmentShapes), uniform grey colour.
  CloneBody(const Skeleton& skeleton, const std::array<SegmentShape, kNumSegments>& shapes,
            const Options& options);
  // Same with DefaultSegmentShapes(skeleton) and default options.
  explicit CloneBody(const Skeleton& skeleton);

  // Index of a grid point within its segment.
  static constexpr int GridIndex(int ring, int sector) { return ring * kNumSectors + sector; }

  // One point.
  const SurfacePoint& point(Segment segment, int index) const {
    return points_[static_cast<int>(segment) * kPointsPerSegment + index];
  }
  // The kPointsPerSegment points of a segment, contiguous.
  const SurfacePoint* segment_points(Segment segment) const {
    return points_.data() + static_cast<int>(segment) * kPointsPerSegment;
  }
  // The skeleton geometry the surface hangs on.
  const Skeleton& skeleton() const { return skeleton_; }

  // Position in the segment frame of (d, theta, r) on `segment`.
  Eigen::Vector3d PointInSegment(Segment segment, double d, double theta, double r) const;
  // World position of a grid point.
  Eigen::Vector3d PointInWorld(const SegmentPoses& world_from_segment, Segment segment,
                               int index) const;

  // Blends an observed radius (metres) of precision `accuracy` (1/m^2) into a
  // point: weighted mean by accuracy, the move bounded by +-e_r, a_r += accuracy.
  void ObserveRadius(Segment segment, int index, double radius, double accuracy);
  // Blends an observed colour (h, s, i) of precision `accuracy`: weighted
  // mean (hue on the circle), a_hsi += accuracy.
  void ObserveColour(Segment segment, int index, const Eigen::Vector3d& hsi, double accuracy);
  // Sets accuracies of a point directly (e.g. the paper's edge / near / far side rule).
  void SetAccuracy(Segment segment, int index, double a_r, double a_hsi);

 private:
  SurfacePoint& mutable_point(Segment segment, int index) {
    return points_[static_cast<int>(segment) * kPointsPerSegment + index];
  }

  Skeleton skeleton_;
  Options options_;
  std::vector<SurfacePoint> points_;  // kNumPoints, allocated once
};

// Superellipse radius at angle theta: (|cos/a|^n + |sin/b|^n)^(-1/n).
double SuperellipseRadius(double half_width, double half_depth, double exponent, double theta);

}  // namespace takeoff
