#include "takeoff/body/clone_body.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"

namespace takeoff {

void CloneBody::Options::Check() const {
  CheckOption(initial_radius_accuracy > 0, "initial_radius_accuracy", initial_radius_accuracy,
              "initial_radius_accuracy > 0");
  CheckOption(initial_colour_accuracy > 0, "initial_colour_accuracy", initial_colour_accuracy,
              "initial_colour_accuracy > 0");
  CheckOption(max_accuracy > 0, "max_accuracy", max_accuracy, "max_accuracy > 0");
  CheckOption(elasticity_fraction >= 0, "elasticity_fraction", elasticity_fraction,
              "elasticity_fraction >= 0");
  CheckOption(elasticity_floor > 0, "elasticity_floor", elasticity_floor, "elasticity_floor > 0");
}

double SuperellipseRadius(double half_width, double half_depth, double exponent, double theta) {
  const double c = std::abs(std::cos(theta)) / half_width;
  const double s = std::abs(std::sin(theta)) / half_depth;
  return std::pow(std::pow(c, exponent) + std::pow(s, exponent), -1.0 / exponent);
}

CloneBody::CloneBody(const Skeleton& skeleton) : CloneBody(skeleton, DefaultSegmentShapes(skeleton), Options()) {}

CloneBody::CloneBody(const Skeleton& skeleton,
                     const std::array<SegmentShape, kNumSegments>& shapes, const Options& options)
    : skeleton_(skeleton), options_(options), points_(kNumPoints) {
  options_.Check();
  for (int s = 0; s < kNumSegments; ++s) {
    const Segment segment = static_cast<Segment>(s);
    const SegmentShape& shape = shapes[s];
    for (int ring = 0; ring < kNumRings; ++ring) {
      const double d = (ring + 0.5) / kNumRings;
      double half_width = shape.half_width_proximal + d * (shape.half_width_distal - shape.half_width_proximal);
      double half_depth = shape.half_depth_proximal + d * (shape.half_depth_distal - shape.half_depth_proximal);
      if (shape.dome) {
        // Widest 40% up the spine, closing at the distal end (the vertex).
        constexpr double kWidest = 0.4;
        const double u = (d - kWidest) / (1.0 - kWidest);
        const double profile = std::sqrt(std::max(0.0, 1.0 - u * u));
        half_width *= profile;
        half_depth *= profile;
      }
      for (int sector = 0; sector < kNumSectors; ++sector) {
        SurfacePoint& p = mutable_point(segment, GridIndex(ring, sector));
        p.d = d;
        p.theta = 2.0 * std::numbers::pi * sector / kNumSectors;
        p.r = SuperellipseRadius(half_width, half_depth, shape.exponent, p.theta);
        p.a_r = options_.initial_radius_accuracy;
        p.a_hsi = options_.initial_colour_accuracy;
        p.e_r = options_.elasticity_fraction * p.r + options_.elasticity_floor;
        p.point_in_segment = PointInSegment(segment, p.d, p.theta, p.r);
      }
    }
  }
}

Eigen::Vector3d CloneBody::PointInSegment(Segment segment, double d, double theta,
                                          double r) const {
  const SegmentGeometry& g = skeleton_.geometry(segment);
  return g.spine_start + d * (g.spine_end - g.spine_start) +
         r * (std::cos(theta) * g.width_axis + std::sin(theta) * g.depth_axis);
}

Eigen::Vector3d CloneBody::PointInWorld(const SegmentPoses& world_from_segment, Segment segment,
                                        int index) const {
  return world_from_segment[static_cast<int>(segment)] * point(segment, index).point_in_segment;
}

void CloneBody::ObserveRadius(Segment segment, int index, double radius, double accuracy) {
  TAKEOFF_DCHECK(index >= 0 && index < kPointsPerSegment);
  if (!(accuracy > 0) || !std::isfinite(radius)) return;
  SurfacePoint& p = mutable_point(segment, index);
  const double blended = (p.a_r * p.r + accuracy * radius) / (p.a_r + accuracy);
  p.r = std::max(0.0, p.r + std::clamp(blended - p.r, -p.e_r, p.e_r));
  p.a_r = std::min(options_.max_accuracy, p.a_r + accuracy);
  p.point_in_segment = PointInSegment(segment, p.d, p.theta, p.r);
}

void CloneBody::ObserveColour(Segment segment, int index, const Eigen::Vector3d& hsi,
                              double accuracy) {
  TAKEOFF_DCHECK(index >= 0 && index < kPointsPerSegment);
  if (!(accuracy > 0) || !hsi.allFinite()) return;
  SurfacePoint& p = mutable_point(segment, index);
  const double w_old = p.a_hsi / (p.a_hsi + accuracy);
  const double w_new = 1.0 - w_old;
  // Hue is a fraction of a turn: average on the circle.
  const double a_old = 2.0 * std::numbers::pi * p.hsi[0];
  const double a_new = 2.0 * std::numbers::pi * hsi[0];
  const double x = w_old * std::cos(a_old) + w_new * std::cos(a_new);
  const double y = w_old * std::sin(a_old) + w_new * std::sin(a_new);
  double hue = std::atan2(y, x) / (2.0 * std::numbers::pi);
  if (hue < 0) hue += 1.0;
  p.hsi[0] = hue;
  p.hsi[1] = w_old * p.hsi[1] + w_new * hsi[1];
  p.hsi[2] = w_old * p.hsi[2] + w_new * hsi[2];
  p.a_hsi = std::min(options_.max_accuracy, p.a_hsi + accuracy);
}

void CloneBody::SetAccuracy(Segment segment, int index, double a_r, double a_hsi) {
  TAKEOFF_DCHECK(index >= 0 && index < kPointsPerSegment);
  SurfacePoint& p = mutable_point(segment, index);
  p.a_r = a_r;
  p.a_hsi = a_hsi;
}

}  // namespace takeoff
