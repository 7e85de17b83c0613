#include "takeoff/track/body_outline.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace takeoff::track {

BodySolids MakeBodySolids(const Skeleton& skeleton,
                          const std::array<SegmentShape, kNumSegments>& shapes) {
  BodySolids solids;
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentGeometry& g = skeleton.geometry(static_cast<Segment>(s));
    SegmentSolid& solid = solids[s];
    solid.start = g.spine_start;
    solid.end = g.spine_end;
    solid.width_axis = g.width_axis;
    solid.depth_axis = g.depth_axis;
    solid.half_width[0] = shapes[s].half_width_proximal;
    solid.half_width[1] = shapes[s].half_width_distal;
    solid.half_depth[0] = shapes[s].half_depth_proximal;
    solid.half_depth[1] = shapes[s].half_depth_distal;
    if (shapes[s].dome) {
      // The head: a dome along the spine; as a capsule its widest section
      // holds at both ends (the round caps close it).
      solid.half_width[0] = solid.half_width[1] = std::max(shapes[s].half_width_proximal, shapes[s].half_width_distal);
      solid.half_depth[0] = solid.half_depth[1] = std::max(shapes[s].half_depth_proximal, shapes[s].half_depth_distal);
    }
  }
  return solids;
}

void ScaleRadii(double scale, BodySolids* solids) {
  for (SegmentSolid& solid : *solids) {
    for (int end = 0; end < 2; ++end) {
      solid.half_width[end] *= scale;
      solid.half_depth[end] *= scale;
    }
  }
}

namespace {

// Half-width of an ellipse (semi-axes hw along u, hd along v) perpendicular
// to the direction `view` projected into its plane.
double SilhouetteHalfWidth(double hw, double hd, double view_u, double view_v) {
  const double norm2 = view_u * view_u + view_v * view_v;
  if (norm2 < 1e-12) return std::max(hw, hd);  // looking along the spine
  // The extent perpendicular to the view within the section plane.
  return std::sqrt((hw * hw * view_v * view_v + hd * hd * view_u * view_u) / norm2);
}

}  // namespace

void ProjectSolids(const Camera& camera, const BodySolids& solids,
                   const SegmentPoses& world_from_segment, ImageCapsules* capsules) {
  const Rigid3d& cam_from_world = camera.cam_from_world();
  const double focal = 0.5 * (camera.intrinsics().fx + camera.intrinsics().fy);
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentSolid& solid = solids[s];
    ImageCapsule& capsule = (*capsules)[s];
    const Rigid3d cam_from_segment = cam_from_world * world_from_segment[s];
    const Eigen::Vector3d start = cam_from_segment * solid.start;
    const Eigen::Vector3d end = cam_from_segment * solid.end;
    const auto a = camera.ProjectFromCamera(start);
    const auto b = camera.ProjectFromCamera(end);
    capsule.visible = a.has_value() && b.has_value();
    if (!capsule.visible) continue;
    capsule.a = a->cast<float>();
    capsule.b = b->cast<float>();
    capsule.depth_a = static_cast<float>(start.z());
    capsule.depth_b = static_cast<float>(end.z());
    const Eigen::Vector3d u = cam_from_segment.rotation * solid.width_axis;
    const Eigen::Vector3d v = cam_from_segment.rotation * solid.depth_axis;
    const Eigen::Vector3d centre = 0.5 * (start + end);
    const Eigen::Vector3d view = centre.normalized();
    const double view_u = view.dot(u);
    const double view_v = view.dot(v);
    capsule.radius_a = static_cast<float>(
        SilhouetteHalfWidth(solid.half_width[0], solid.half_depth[0], view_u, view_v) * focal / start.z());
    capsule.radius_b = static_cast<float>(
        SilhouetteHalfWidth(solid.half_width[1], solid.half_depth[1], view_u, view_v) * focal / end.z());
  }
}

void DrawCapsules(const ImageCapsules& capsules, cv::Mat* mask) {
  for (const ImageCapsule& c : capsules) {
    if (!c.visible) continue;
    // A tapered capsule: the quadrilateral between the two end circles, and the circles.
    const Eigen::Vector2f ab = c.b - c.a;
    const float length = ab.norm();
    const Eigen::Vector2f n = length > 1e-3f ? Eigen::Vector2f(-ab.y() / length, ab.x() / length)
                                             : Eigen::Vector2f(1, 0);
    auto point = [](const Eigen::Vector2f& p) { return cv::Point(cvRound(p.x() - 0.5f), cvRound(p.y() - 0.5f)); };
    const cv::Point quad[4] = {point(c.a + c.radius_a * n), point(c.b + c.radius_b * n),
                               point(c.b - c.radius_b * n), point(c.a - c.radius_a * n)};
    cv::fillConvexPoly(*mask, quad, 4, cv::Scalar(255));
    cv::circle(*mask, point(c.a), cvRound(c.radius_a), cv::Scalar(255), cv::FILLED);
    cv::circle(*mask, point(c.b), cvRound(c.radius_b), cv::Scalar(255), cv::FILLED);
  }
}

}  // namespace takeoff::track
