#include "takeoff/track/initialise.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "takeoff/body/kinematics.h"
#include "takeoff/geom/rotation.h"

namespace takeoff::track {

std::optional<Eigen::Vector3d> FloorPoint(const Camera& camera, const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d centre = camera.world_from_camera().translation;
  const Eigen::Vector3d direction = camera.BackProjectToWorld(pixel, 1.0) - centre;
  if (direction.z() >= -1e-9) return std::nullopt;
  const double t = -centre.z() / direction.z();
  return centre + t * direction;
}

std::optional<double> StatureFromBox(const Camera& camera, const cv::Rect& box) {
  if (box.width <= 0 || box.height <= 0) return std::nullopt;
  const double u = box.x + 0.5 * box.width;
  const auto feet = FloorPoint(camera, Eigen::Vector2d(u, box.y + box.height));
  if (!feet) return std::nullopt;
  const Eigen::Vector3d centre = camera.world_from_camera().translation;
  const Eigen::Vector3d direction = camera.BackProjectToWorld(Eigen::Vector2d(u, box.y), 1.0) - centre;
  const double horizontal = std::hypot(direction.x(), direction.y());
  const double feet_distance = std::hypot(feet->x() - centre.x(), feet->y() - centre.y());
  if (horizontal < 1e-9) return std::nullopt;
  const double top = centre.z() + direction.z() * feet_distance / horizontal;
  if (!(top > 0)) return std::nullopt;
  return top;
}

std::optional<CameraPose> CameraPoseFromBox(const CameraIntrinsics& intrinsics, const cv::Rect& box,
                                            double stature) {
  if (box.height <= 1 || stature <= 0) return std::nullopt;
  // Level camera: v = cy + fy (height - z) / depth for a point at depth `depth`.
  const double v_feet = box.y + box.height;
  const double v_head = box.y;
  const double depth = intrinsics.fy * stature / (v_feet - v_head);
  const double height = (v_feet - intrinsics.cy) * depth / intrinsics.fy;
  if (!(height > 0.05)) return std::nullopt;
  CameraPose pose;
  pose.height = height;
  return pose;
}

std::vector<StartingPose> StartingPoses(const PoseScorer& scorer, const FrameTarget& target,
                                        const cv::Rect& box, int num_headings,
                                        const LocalFitOptions& fit) {
  std::vector<StartingPose> starts;
  const auto feet = FloorPoint(scorer.camera(), Eigen::Vector2d(box.x + 0.5 * box.width, box.y + box.height));
  if (!feet) return starts;
  LocalFitWorkspace workspace;
  const MotionPrior no_prior;
  for (int h = 0; h < num_headings; ++h) {
    StartingPose start;
    start.heading = 2 * M_PI * h / num_headings;
    start.pose = StandingPose(scorer.skeleton(), feet->x(), feet->y());
    start.pose.root_rotation = start.heading * Eigen::Vector3d::UnitZ();
    start.cost = LocalFit(scorer, target, no_prior, fit, &workspace, &start.pose);
    starts.push_back(start);
  }
  std::sort(starts.begin(), starts.end(),
            [](const StartingPose& a, const StartingPose& b) { return a.cost < b.cost; });
  return starts;
}

double FitRadiusScale(const Skeleton& skeleton, const BodySolids& solids, const Camera& camera,
                      const ScoringOptions& scoring, const FrameTarget& target, const cv::Rect& box,
                      const std::vector<double>& scales, int num_headings, const LocalFitOptions& fit) {
  double best_scale = 1.0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (double scale : scales) {
    BodySolids scaled = solids;
    ScaleRadii(scale, &scaled);
    const PoseScorer scorer(skeleton, scaled, camera, scoring);
    const std::vector<StartingPose> starts = StartingPoses(scorer, target, box, num_headings, fit);
    if (!starts.empty() && starts[0].cost < best_cost) {
      best_cost = starts[0].cost;
      best_scale = scale;
    }
  }
  return best_scale;
}

}  // namespace takeoff::track
