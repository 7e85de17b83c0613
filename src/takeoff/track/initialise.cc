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

// The cue term's robust cost of `residual_px` at precision `sigma_px`.
double RobustCost(double residual_px, double sigma_px, const ScoringOptions& scoring) {
  const double r = residual_px / sigma_px;
  return CueRobustCost(r * r, static_cast<double>(scoring.cue_clamp));
}

}  // namespace

double FaceCost(const Camera& camera, double stature, const ScoringOptions& scoring,
                const KeypointEvidence* keypoints, const Pose& pose) {
  if (keypoints == nullptr) return 0;
  const auto& face = keypoints->face;
  const CueCandidate& nose = face[static_cast<int>(FacePoint::kNose)];
  const CueCandidate& left_ear = face[static_cast<int>(FacePoint::kLeftEar)];
  const CueCandidate& right_ear = face[static_cast<int>(FacePoint::kRightEar)];
  const float min_score = scoring.cue_min_score;
  const bool left_seen = left_ear.score >= min_score && left_ear.score > 0;
  const bool right_seen = right_ear.score >= min_score && right_ear.score > 0;
  const bool nose_seen = nose.score >= min_score && nose.score > 0;
  if (!(left_seen || right_seen)) return 0;
  // The pelvis' forward and left, horizontal (shorter as the body tips).
  const Eigen::Quaterniond rotation = QuaternionFromRotationVector(pose.root_rotation);
  Eigen::Vector3d forward = rotation * Eigen::Vector3d::UnitY();
  forward.z() = 0;
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(forward);
  const Eigen::Vector3d& at = pose.root_position;
  auto column = [&](const Eigen::Vector3d& point) -> std::optional<double> {
    const auto pixel = camera.Project(point);
    if (!pixel) return std::nullopt;
    return pixel->x();
  };
  const double sigma = std::max<double>(scoring.cue_sigma_px, keypoints->cell_px);
  double cost = 0;
  if (nose_seen) {
    const double ears = left_seen && right_seen ? 0.5 * (left_ear.pixel.x() + right_ear.pixel.x())
                                                : (left_seen ? left_ear.pixel.x() : right_ear.pixel.x());
    const auto ahead = column(at + kNoseAheadOfEars * stature * forward);
    const auto centre = column(at);
    if (ahead && centre) {
      const float score = std::min(nose.score, left_seen && right_seen ? 0.5f * (left_ear.score + right_ear.score)
                                                                       : (left_seen ? left_ear.score : right_ear.score));
      cost += scoring.cue_weight * score * RobustCost((nose.pixel.x() - ears) - (*ahead - *centre), sigma, scoring);
    }
  }
  if (left_seen && right_seen) {
    const auto to_left = column(at + kHalfEarSpan * stature * left);
    const auto to_right = column(at - kHalfEarSpan * stature * left);
    if (to_left && to_right) {
      const float score = std::min(left_ear.score, right_ear.score);
      cost += scoring.cue_weight * score *
              RobustCost((left_ear.pixel.x() - right_ear.pixel.x()) - (*to_left - *to_right), sigma, scoring);
    }
  }
  return cost;
}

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
                                        const LocalFitOptions& fit, double face_weight) {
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
    if (face_weight > 0) {
      start.face_cost = face_weight * FaceCost(scorer.camera(), scorer.skeleton().Stature(), scorer.options(),
                                               target.keypoints(), start.pose);
    }
    starts.push_back(start);
  }
  std::sort(starts.begin(), starts.end(), [](const StartingPose& a, const StartingPose& b) {
    return a.cost + a.face_cost < b.cost + b.face_cost;
  });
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
