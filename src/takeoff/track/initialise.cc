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
  if (!(depth > 0) || !std::isfinite(depth)) return std::nullopt;
  const double height = (v_feet - intrinsics.cy) * depth / intrinsics.fy;
  CameraPose pose;
  // Feet at the horizon or above it: not on this camera's floor.
  pose.height = height > 0.05 ? height : kDefaultCameraHeightM;
  return pose;
}

std::optional<Eigen::Vector3d> SupportPoint(const Camera& camera, const cv::Rect& box, double stature) {
  if (box.width <= 0 || box.height <= 1 || !(stature > 0)) return std::nullopt;
  const double u = box.x + 0.5 * box.width;
  const Eigen::Vector2d feet_pixel(u, box.y + box.height);
  if (auto floor = FloorPoint(camera, feet_pixel)) {
    const auto measured = StatureFromBox(camera, box);
    floor->z() = 0;  // on the floor exactly, not to rounding
    if (measured && *measured <= kMaxReachOfStature * stature) return floor;
  }
  // The top of a vertical of `stature` above a point on the feet's ray lies
  // on the plane through the camera centre and the box's top row.
  const Eigen::Vector3d centre = camera.world_from_camera().translation;
  const Eigen::Vector3d feet_ray = camera.BackProjectToWorld(feet_pixel, 1.0) - centre;
  const Eigen::Vector3d top_left = camera.BackProjectToWorld(Eigen::Vector2d(u - 0.5 * box.width, box.y), 1.0) - centre;
  const Eigen::Vector3d top_right = camera.BackProjectToWorld(Eigen::Vector2d(u + 0.5 * box.width, box.y), 1.0) - centre;
  const Eigen::Vector3d normal = top_left.cross(top_right);
  const double along = feet_ray.dot(normal);
  if (std::abs(along) < 1e-12) return std::nullopt;
  // (t feet_ray + stature z) . normal = 0
  const double t = -stature * normal.z() / along;
  if (!(t > 0)) return std::nullopt;
  return centre + t * feet_ray;
}

namespace {

// The mean image row of the joints of a left/right pair whose score reaches `min_score`.
std::optional<float> PairRow(const KeypointEvidence& keypoints, CueJoint left, CueJoint right, float min_score) {
  float sum = 0;
  int n = 0;
  for (CueJoint joint : {left, right}) {
    const int j = static_cast<int>(joint);
    if (keypoints.count[j] > 0 && keypoints.candidates[j][0].score >= min_score) {
      sum += keypoints.candidates[j][0].pixel.y();
      ++n;
    }
  }
  if (n == 0) return std::nullopt;
  return sum / n;
}

}  // namespace

bool DetectorAllowsUprightStart(const KeypointEvidence* keypoints) {
  if (keypoints == nullptr || keypoints->empty()) return true;
  constexpr float kSure = 0.3f;    // the trunk: a person is there
  constexpr float kPlaced = 0.1f;  // the ankles and the rows compared: placed, if not sure
  const KeypointEvidence& k = *keypoints;
  if (!PairRow(k, CueJoint::kLeftShoulder, CueJoint::kRightShoulder, kSure) ||
      !PairRow(k, CueJoint::kLeftHip, CueJoint::kRightHip, kSure)) {
    return false;
  }
  const auto shoulders = PairRow(k, CueJoint::kLeftShoulder, CueJoint::kRightShoulder, kPlaced);
  const auto hips = PairRow(k, CueJoint::kLeftHip, CueJoint::kRightHip, kPlaced);
  const auto ankles = PairRow(k, CueJoint::kLeftAnkle, CueJoint::kRightAnkle, kPlaced);
  if (!ankles) return false;
  const float trunk_drop = *hips - *shoulders;
  return trunk_drop > 0 && *ankles - *hips >= 0.5f * trunk_drop;
}

std::vector<StartingPose> StartingPoses(const PoseScorer& scorer, const FrameTarget& target,
                                        const cv::Rect& box, int num_headings,
                                        const LocalFitOptions& fit) {
  std::vector<StartingPose> starts;
  if (!DetectorAllowsUprightStart(target.keypoints())) return starts;
  const auto feet = SupportPoint(scorer.camera(), box, scorer.skeleton().Stature());
  if (!feet) return starts;
  LocalFitWorkspace workspace;
  const MotionPrior no_prior;
  for (int h = 0; h < num_headings; ++h) {
    StartingPose start;
    start.heading = 2 * M_PI * h / num_headings;
    start.pose = StandingPose(scorer.skeleton(), feet->x(), feet->y());
    start.pose.root_position.z() += feet->z();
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
