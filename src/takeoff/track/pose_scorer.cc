#include "takeoff/track/pose_scorer.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "takeoff/core/error.h"
#include "takeoff/track/pose_space.h"

namespace takeoff::track {

void ScoringOptions::Check() const {
  CheckOption(clamp_px > 0, "scoring.clamp_px", clamp_px, "must be > 0");
  CheckOption(inside_sigma_px > 0, "scoring.inside_sigma_px", inside_sigma_px, "must be > 0");
  CheckOption(cover_sigma_px > 0, "scoring.cover_sigma_px", cover_sigma_px, "must be > 0");
  CheckOption(cover_tolerance_px >= 0, "scoring.cover_tolerance_px", cover_tolerance_px, "must be >= 0");
  CheckOption(edge_weight >= 0, "scoring.edge_weight", edge_weight, "must be >= 0");
  CheckOption(edge_gradient > 0, "scoring.edge_gradient", edge_gradient, "must be > 0");
  CheckOption(cover_samples >= 16 && cover_samples <= kMaxCoverSamples, "scoring.cover_samples", cover_samples, "must be in [16, 256]");
  CheckOption(equilibrium_weight >= 0, "scoring.equilibrium_weight", equilibrium_weight, "must be >= 0");
  CheckOption(off_sagittal_weight >= 0, "scoring.off_sagittal_weight", off_sagittal_weight, "must be >= 0");
  CheckOption(floor_sigma_m > 0, "scoring.floor_sigma_m", floor_sigma_m, "must be > 0");
  CheckOption(support_sigma_m > 0, "scoring.support_sigma_m", support_sigma_m, "must be > 0");
  CheckOption(support_weight >= 0, "scoring.support_weight", support_weight, "must be >= 0");
  CheckOption(min_head_height_m >= 0, "scoring.min_head_height_m", min_head_height_m, "must be >= 0");
  CheckOption(shutter >= 0 && shutter <= 1, "scoring.shutter", shutter, "must be in [0, 1]");
  CheckOption(region_weight >= 0, "scoring.region_weight", region_weight, "must be >= 0");
  CheckOption(region_sigma > 0, "scoring.region_sigma", region_sigma, "must be > 0");
  CheckOption(region_clamp > 0, "scoring.region_clamp", region_clamp, "must be > 0");
  CheckOption(region_accuracy > 0, "scoring.region_accuracy", region_accuracy, "must be > 0");
  CheckOption(cue_weight >= 0, "scoring.cue_weight", cue_weight, "must be >= 0");
  CheckOption(cue_sigma_px > 0, "scoring.cue_sigma_px", cue_sigma_px, "must be > 0");
  CheckOption(cue_clamp > 0, "scoring.cue_clamp", cue_clamp, "must be > 0");
  CheckOption(cue_swap_penalty >= 0, "scoring.cue_swap_penalty", cue_swap_penalty, "must be >= 0");
  CheckOption(cue_min_score >= 0 && cue_min_score <= 1, "scoring.cue_min_score", cue_min_score, "must be in [0, 1]");
}

void FrameTarget::Prepare(const vision::Evidence& evidence, int max_samples) {
  distance_outside_ = &evidence.distance_outside;
  gradient_magnitude_ = &evidence.gradient_magnitude;
  gradient_orientation_ = &evidence.gradient_orientation;
  keypoints_ = nullptr;
  appearance_ = nullptr;
  num_samples_ = 0;
  area_ = 0;
  const cv::Rect box = evidence.status.athlete_box;
  if (box.area() <= 0) return;
  max_samples = std::clamp(max_samples, 1, kMaxCoverSamples);
  area_ = cv::countNonZero(evidence.silhouette(box));
  if (area_ == 0) return;
  // A grid step that gives about max_samples pixels inside the silhouette;
  // shrink it until enough land inside (thin poses), then take every k-th.
  double step = std::max(1.0, std::sqrt(static_cast<double>(area_) / max_samples));
  for (int attempt = 0; attempt < 4; ++attempt) {
    int count = 0;
    for (double y = box.y + 0.5 * step; y < box.y + box.height; y += step) {
      const uint8_t* row = evidence.silhouette.ptr<uint8_t>(static_cast<int>(y));
      for (double x = box.x + 0.5 * step; x < box.x + box.width; x += step) {
        if (row[static_cast<int>(x)] == 0) continue;
        if (count < kMaxCoverSamples) {
          samples_[count] = Eigen::Vector2f(static_cast<float>(std::floor(x) + 0.5),
                                            static_cast<float>(std::floor(y) + 0.5));
        }
        ++count;
      }
    }
    if (count <= max_samples || attempt == 3) {
      num_samples_ = std::min(count, max_samples);
      const bool coloured = evidence.hue.size() == evidence.silhouette.size() &&
                            evidence.saturation.size() == evidence.silhouette.size() &&
                            evidence.intensity.size() == evidence.silhouette.size();
      for (int i = 0; i < num_samples_; ++i) {
        const int x = static_cast<int>(samples_[i].x());
        const int y = static_cast<int>(samples_[i].y());
        colours_[i] = coloured ? RegionColour(evidence.hue.at<float>(y, x), evidence.saturation.at<float>(y, x),
                                              evidence.intensity.at<float>(y, x))
                               : Eigen::Vector3f::Zero();
      }
      return;
    }
    step *= std::sqrt(static_cast<double>(count) / max_samples) * 1.02;
  }
}

namespace {

// Whether a DOF moves a segment out of the body's sagittal plane.
bool IsOffSagittal(const DofInfo& dof) {
  return dof.name.ends_with("_abduction") || dof.name.ends_with("_rotation") ||
         dof.name.ends_with("_lateral_flexion");
}

}  // namespace

PoseScorer::PoseScorer(const Skeleton& skeleton, const BodySolids& solids, const Camera& camera,
                       const ScoringOptions& options)
    : skeleton_(skeleton), solids_(solids), camera_(camera), options_(options) {
  options_.Check();
  for (int i = 0; i < kNumJointDofs; ++i) {
    const double weight =
        options_.equilibrium_weight * (IsOffSagittal(kDofTable[i]) ? options_.off_sagittal_weight : 1.0);
    equilibrium_scale_[i] = std::sqrt(weight) / kDofTable[i].spread;
  }
  // The detector's joints are the model's joint centres (segment origins);
  // the nose is the front of the head's solid, halfway up.
  auto set = [&](CueJoint joint, Segment segment) { cue_points_[static_cast<int>(joint)].segment = segment; };
  set(CueJoint::kLeftShoulder, Segment::kLeftUpperArm);
  set(CueJoint::kRightShoulder, Segment::kRightUpperArm);
  set(CueJoint::kLeftElbow, Segment::kLeftForearm);
  set(CueJoint::kRightElbow, Segment::kRightForearm);
  set(CueJoint::kLeftWrist, Segment::kLeftHand);
  set(CueJoint::kRightWrist, Segment::kRightHand);
  set(CueJoint::kLeftHip, Segment::kLeftThigh);
  set(CueJoint::kRightHip, Segment::kRightThigh);
  set(CueJoint::kLeftKnee, Segment::kLeftShank);
  set(CueJoint::kRightKnee, Segment::kRightShank);
  set(CueJoint::kLeftAnkle, Segment::kLeftFoot);
  set(CueJoint::kRightAnkle, Segment::kRightFoot);
  const SegmentSolid& head = solids_[static_cast<int>(Segment::kHead)];
  CueJointPoint& nose = cue_points_[static_cast<int>(CueJoint::kNose)];
  nose.segment = Segment::kHead;
  nose.in_segment = 0.5 * (head.start + head.end) +
                    0.5 * (head.half_depth[0] + head.half_depth[1]) * head.depth_axis;
}

int PoseScorer::NumResiduals(const FrameTarget& target) const {
  return kNumSegments * (kInsideAlong * kInsideAcross + 2 * kEdgeAlong) +
         (target.appearance() ? 2 : 1) * target.num_cover_samples() + kNumCueJoints + kNumJointDofs +
         kNumPoseDofs + kNumFloorResiduals;
}

namespace {

// Bilinear look-up of a CV_32FC1 image at a formats.md pixel position;
// `outside` beyond the image.
float Sample(const cv::Mat& image, float u, float v, float outside) {
  const float x = u - 0.5f;
  const float y = v - 0.5f;
  if (!(x >= 0 && y >= 0 && x < image.cols - 1 && y < image.rows - 1)) return outside;
  const int x0 = static_cast<int>(x);
  const int y0 = static_cast<int>(y);
  const float fx = x - x0;
  const float fy = y - y0;
  const float* r0 = image.ptr<float>(y0) + x0;
  const float* r1 = image.ptr<float>(y0 + 1) + x0;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

// Nearest-pixel look-up; `outside` beyond the image.
float SampleNearest(const cv::Mat& image, float u, float v, float outside) {
  const int x = static_cast<int>(std::floor(u));
  const int y = static_cast<int>(std::floor(v));
  if (x < 0 || y < 0 || x >= image.cols || y >= image.rows) return outside;
  return image.ptr<float>(y)[x];
}

// A projected capsule ready for many distance queries.
struct CapsuleQuery {
  Eigen::Vector2f a;
  Eigen::Vector2f ab;
  float inverse_length2 = 0;  // 1 / |ab|^2, 0 for a point
  float radius_a = 0;
  float radius_slope = 0;     // radius_b - radius_a
  float max_radius = 0;
  float depth_a = 0;          // camera depth at a, metres
  float depth_slope = 0;      // depth_b - depth_a
  int segment = 0;
};
using CapsuleQueries = std::array<CapsuleQuery, kNumSegments>;

// The visible capsules as queries; returns how many.
int PrepareQueries(const ImageCapsules& capsules, CapsuleQueries* queries) {
  int n = 0;
  for (int s = 0; s < kNumSegments; ++s) {
    const ImageCapsule& c = capsules[s];
    if (!c.visible) continue;
    CapsuleQuery& q = (*queries)[n++];
    q.segment = s;
    q.depth_a = c.depth_a;
    q.depth_slope = c.depth_b - c.depth_a;
    q.a = c.a;
    q.ab = c.b - c.a;
    const float length2 = q.ab.squaredNorm();
    q.inverse_length2 = length2 > 1e-6f ? 1.0f / length2 : 0.0f;
    q.radius_a = c.radius_a;
    q.radius_slope = c.radius_b - c.radius_a;
    q.max_radius = std::max(c.radius_a, c.radius_b);
  }
  return n;
}

// Signed distance from p to the nearest capsule surface (negative inside),
// at most `limit`. A capsule whose spine is further than limit + its
// largest radius is skipped without a square root.
float NearestCapsule(const CapsuleQueries& queries, int count, const Eigen::Vector2f& p, float limit) {
  float best = limit;
  for (int i = 0; i < count; ++i) {
    const CapsuleQuery& q = queries[i];
    const Eigen::Vector2f ap = p - q.a;
    const float t = std::clamp(ap.dot(q.ab) * q.inverse_length2, 0.0f, 1.0f);
    const float d2 = (ap - t * q.ab).squaredNorm();
    const float reach = best + q.max_radius;
    if (reach > 0 && d2 >= reach * reach) continue;
    best = std::min(best, std::sqrt(d2) - (q.radius_a + t * q.radius_slope));
  }
  return best;
}

// The capsule in front at p: the nearest to the camera of those whose
// outline, shrunk by `inset` pixels, contains p; its index in `queries` and
// where along its spine (0..1) in `*along`; -1 where none does.
int FrontCapsule(const CapsuleQueries& queries, int count, const Eigen::Vector2f& p, float inset, float* along) {
  int front = -1;
  float front_depth = std::numeric_limits<float>::infinity();
  for (int i = 0; i < count; ++i) {
    const CapsuleQuery& q = queries[i];
    const Eigen::Vector2f ap = p - q.a;
    const float t = std::clamp(ap.dot(q.ab) * q.inverse_length2, 0.0f, 1.0f);
    const float radius = q.radius_a + t * q.radius_slope - inset;
    if (radius <= 0 || (ap - t * q.ab).squaredNorm() >= radius * radius) continue;
    const float depth = q.depth_a + t * q.depth_slope;
    if (depth < front_depth) {
      front_depth = depth;
      front = i;
      *along = t;
    }
  }
  return front;
}

// Which ring of its segment a point `along` the spine (0..1) lies in.
int RingAt(float along) { return std::clamp(static_cast<int>(along * kAppearanceRings), 0, kAppearanceRings - 1); }

// Whether the expected motion is fast enough to smear the picture.
bool MovesFast(const PoseVector& velocity) {
  return velocity.segment<3>(kRootRotationIndex).norm() > DegToRad(6) ||
         velocity.head<3>().norm() > 0.04 ||
         velocity.tail<kNumJointDofs>().cwiseAbs().maxCoeff() > DegToRad(12);
}

}  // namespace

double PoseScorer::Residuals(const Pose& pose, const FrameTarget& target, const MotionPrior& prior,
                             double* residuals, FitQuality* quality) const {
  SegmentPoses world_from_segment;
  ForwardKinematics(skeleton_, pose, &world_from_segment);
  ImageCapsules capsules;
  ProjectSolids(camera_, solids_, world_from_segment, &capsules);

  const float clamp = options_.clamp_px;
  int n = 0;
  int inside_hits = 0;
  // Inside: the model's area should lie in the silhouette.
  const cv::Mat& outside = target.distance_outside();
  for (const ImageCapsule& c : capsules) {
    const Eigen::Vector2f ab = c.b - c.a;
    const float length = ab.norm();
    const Eigen::Vector2f normal =
        length > 1e-3f ? Eigen::Vector2f(-ab.y() / length, ab.x() / length) : Eigen::Vector2f(1, 0);
    for (int i = 0; i < kInsideAlong; ++i) {
      const float t = (i + 0.5f) / kInsideAlong;
      const Eigen::Vector2f centre = c.a + t * ab;
      const float radius = c.radius_a + t * (c.radius_b - c.radius_a);
      for (int j = 0; j < kInsideAcross; ++j) {
        const float across = (kInsideAcross == 1) ? 0.0f : (2.0f * j / (kInsideAcross - 1) - 1.0f) * 0.6f;
        const Eigen::Vector2f p = centre + across * radius * normal;
        const float d = c.visible ? std::min(Sample(outside, p.x(), p.y(), clamp), clamp) : clamp;
        inside_hits += d < 2.0f;
        residuals[n++] = d / options_.inside_sigma_px;
      }
    }
  }

  // Edge: the outline of each segment should lie on image edges across it.
  const cv::Mat& magnitude = target.gradient_magnitude();
  const cv::Mat& orientation = target.gradient_orientation();
  const float edge_scale = options_.edge_weight;
  for (const ImageCapsule& c : capsules) {
    const Eigen::Vector2f ab = c.b - c.a;
    const float length = ab.norm();
    const Eigen::Vector2f normal =
        length > 1e-3f ? Eigen::Vector2f(-ab.y() / length, ab.x() / length) : Eigen::Vector2f(1, 0);
    for (int side = -1; side <= 1; side += 2) {
      for (int i = 0; i < kEdgeAlong; ++i) {
        const float t = (i + 0.5f) / kEdgeAlong;
        const float radius = c.radius_a + t * (c.radius_b - c.radius_a);
        const Eigen::Vector2f p = c.a + t * ab + static_cast<float>(side) * radius * normal;
        float support = 0;
        if (c.visible) {
          const float g = SampleNearest(magnitude, p.x(), p.y(), 0.0f);
          const float angle = SampleNearest(orientation, p.x(), p.y(), 0.0f);
          const float alignment = std::abs(std::cos(angle) * normal.x() + std::sin(angle) * normal.y());
          support = std::min(1.0f, g / options_.edge_gradient) * alignment;
        }
        residuals[n++] = edge_scale * (1.0f - support);
      }
    }
  }

  // Cover: every silhouette sample should be near the model (or the model
  // smeared back over the exposure, when it moves fast).
  const bool smear = options_.shutter > 0 && MovesFast(prior.velocity);
  ImageCapsules smeared;
  if (smear) {
    const Pose earlier = ApplyStep(pose, -options_.shutter * prior.velocity);
    SegmentPoses earlier_segments;
    ForwardKinematics(skeleton_, earlier, &earlier_segments);
    ProjectSolids(camera_, solids_, earlier_segments, &smeared);
  }
  CapsuleQueries queries;
  CapsuleQueries smeared_queries;
  const int num_queries = PrepareQueries(capsules, &queries);
  const int num_smeared = smear ? PrepareQueries(smeared, &smeared_queries) : 0;
  int cover_hits = 0;
  for (int i = 0; i < target.num_cover_samples(); ++i) {
    const Eigen::Vector2f& q = target.cover_sample(i);
    float d = NearestCapsule(queries, num_queries, q, clamp);
    if (smear && d > 0) d = std::min(d, NearestCapsule(smeared_queries, num_smeared, q, clamp));
    cover_hits += d < 2.0f;
    d = std::clamp(d - options_.cover_tolerance_px, 0.0f, clamp);
    residuals[n++] = d / options_.cover_sigma_px;
  }

  // Region (Equation 3): the colour of the segment in front at each cover
  // sample against the pixel's, where the texture has been learned there;
  // no residuals at all without a texture.
  if (const BodyAppearance* appearance = target.appearance()) {
    for (int i = 0; i < target.num_cover_samples(); ++i) {
      float residual = 0;
      float along = 0;
      const int front = FrontCapsule(queries, num_queries, target.cover_sample(i), 0.0f, &along);
      if (front >= 0) {
        const Segment segment = static_cast<Segment>(queries[front].segment);
        const int ring = RingAt(along);
        const float seen = appearance->observations(segment, ring);
        if (seen > 0) {
          const float accuracy = std::min(1.0f, seen / options_.region_accuracy);
          const float difference = (target.cover_colour(i) - appearance->colour(segment, ring)).norm();
          residual = std::sqrt(options_.region_weight * accuracy) *
                     std::min(difference / options_.region_sigma, options_.region_clamp);
        }
      }
      residuals[n++] = residual;
    }
  }

  // Cue: each joint near one of the detector's candidates for it.
  const int cue_first = n;
  CueResiduals(world_from_segment, target.keypoints(), residuals + n);
  n += kNumCueJoints;

  // Priors: equilibria, motion, floor.
  for (int i = 0; i < kNumJointDofs; ++i) {
    residuals[n++] = equilibrium_scale_[i] * (pose.joint_angles[i] - kDofTable[i].equilibrium);
  }
  if (prior.active) {
    const PoseVector off = Difference(pose, prior.predicted);
    for (int i = 0; i < kNumPoseDofs; ++i) residuals[n++] = off[i] / prior.sigma[i];
  } else {
    for (int i = 0; i < kNumPoseDofs; ++i) residuals[n++] = 0;
  }
  // Floor: nothing below it (strong), and the lowest point of the feet and
  // hands drawn towards it, Cauchy-robust: a quadratic pull within a few
  // centimetres (the body stands on something unless the image says
  // otherwise: this ties the depth in stance, where a weak pull let standing
  // feet float 10-20 cm above the floor), growing only logarithmically
  // beyond, so a flight costs every airborne particle about the same.
  const double ankle_height = skeleton_.dimension(Dimension::kAnkleHeight);
  double lowest = 1e9;
  for (Segment foot : {Segment::kLeftFoot, Segment::kRightFoot}) {
    const Eigen::Vector3d toe_tip = solids_[static_cast<int>(foot)].end;
    const Eigen::Vector3d heel(0, 0, -ankle_height);
    const Eigen::Vector3d toe(toe_tip.x(), toe_tip.y(), -ankle_height);
    for (const Eigen::Vector3d& point : {heel, toe}) {
      const double z = (world_from_segment[static_cast<int>(foot)] * point).z();
      lowest = std::min(lowest, z);
      residuals[n++] = std::max(0.0, -z) / options_.floor_sigma_m;
    }
  }
  for (Segment hand : {Segment::kLeftHand, Segment::kRightHand}) {
    const Eigen::Vector3d tip = solids_[static_cast<int>(hand)].end;
    const double z = (world_from_segment[static_cast<int>(hand)] * tip).z();
    lowest = std::min(lowest, z);
    residuals[n++] = std::max(0.0, -z) / options_.floor_sigma_m;
  }
  const double clearance = std::max(0.0, lowest) / options_.support_sigma_m;
  residuals[n++] = std::sqrt(options_.support_weight * std::log1p(clearance * clearance));
  // The head stays well off the floor (no skill lands on it): this rules out
  // the upside-down body that fits an upright silhouette as well.
  const double head_z = (world_from_segment[static_cast<int>(Segment::kHead)] *
                         (0.5 * (solids_[static_cast<int>(Segment::kHead)].start +
                                 solids_[static_cast<int>(Segment::kHead)].end))).z();
  residuals[n++] = std::max(0.0, options_.min_head_height_m - head_z) / options_.floor_sigma_m;

  double cost = 0;
  for (int i = 0; i < n; ++i) cost += residuals[i] * residuals[i];
  if (quality) {
    quality->cost = cost;
    quality->inside_fraction = static_cast<double>(inside_hits) / (kNumSegments * kInsideAlong * kInsideAcross);
    quality->cover_fraction =
        target.num_cover_samples() > 0 ? static_cast<double>(cover_hits) / target.num_cover_samples() : 0.0;
    quality->cue_cost = 0;
    for (int i = cue_first; i < cue_first + kNumCueJoints; ++i) quality->cue_cost += residuals[i] * residuals[i];
  }
  return cost;
}

namespace {

// Weighted cost of a model joint at `pixel` (nullopt: behind the camera)
// against one detected joint's candidates; 0 when the detector has nothing
// it trusts there. Cauchy-robust: quadratic within a few sigma, logarithmic
// beyond, so the pull on a joint is bounded (a wrong detection cannot drag
// the body) but never zero (a fast limb far from its prediction is still
// drawn in).
float CueJointCost(const std::optional<Eigen::Vector2d>& pixel, const KeypointEvidence& keypoints, int joint,
                   const ScoringOptions& options, float sigma) {
  const int count = keypoints.count[joint];
  if (count == 0) return 0;
  const auto& candidates = keypoints.candidates[joint];
  const float best_score = candidates[0].score;
  if (best_score < options.cue_min_score || best_score <= 0) return 0;
  float cost = 4.0f * options.cue_clamp * options.cue_clamp;
  if (pixel) {
    const Eigen::Vector2f p = pixel->cast<float>();
    for (int k = 0; k < count; ++k) {
      // A weaker peak costs up to two sigma more than the strongest.
      const float offset = 4.0f * (1.0f - candidates[k].score / best_score);
      const float d2 = (p - candidates[k].pixel).squaredNorm() / (sigma * sigma);
      cost = std::min(cost, CueRobustCost(d2, options.cue_clamp) + offset);
    }
  }
  return options.cue_weight * best_score * cost;
}

}  // namespace

void PoseScorer::CueResiduals(const SegmentPoses& world_from_segment, const KeypointEvidence* keypoints,
                              double* residuals) const {
  std::fill(residuals, residuals + kNumCueJoints, 0.0);
  if (keypoints == nullptr || options_.cue_weight <= 0) return;
  const float sigma = std::max(options_.cue_sigma_px, keypoints->cell_px);
  std::array<std::optional<Eigen::Vector2d>, kNumCueJoints> pixels;
  // Every joint's projection: a pair's crossed scoring needs a side the
  // detector did not see.
  for (int j = 0; j < kNumCueJoints; ++j) {
    const CueJointPoint& point = cue_points_[j];
    pixels[j] = camera_.Project(world_from_segment[static_cast<int>(point.segment)] * point.in_segment);
  }
  const int nose = static_cast<int>(CueJoint::kNose);
  residuals[nose] = std::sqrt(CueJointCost(pixels[nose], *keypoints, nose, options_, sigma));
  // Left and right in pairs (they follow each other in CueJoint): a detector
  // that swapped the sides of a limb costs a fixed penalty, not the distance
  // between them, so which limb is which is left to the silhouette, the edges
  // and the motion, and the detector's sides only lean on the decision.
  for (int left = nose + 1; left + 1 < kNumCueJoints; left += 2) {
    const int right = left + 1;
    const float straight_left = CueJointCost(pixels[left], *keypoints, left, options_, sigma);
    const float straight_right = CueJointCost(pixels[right], *keypoints, right, options_, sigma);
    const float crossed_left = CueJointCost(pixels[left], *keypoints, right, options_, sigma);
    const float crossed_right = CueJointCost(pixels[right], *keypoints, left, options_, sigma);
    const float penalty = options_.cue_swap_penalty * options_.cue_weight;
    if (straight_left + straight_right <= crossed_left + crossed_right + penalty) {
      residuals[left] = std::sqrt(straight_left);
      residuals[right] = std::sqrt(straight_right);
    } else {
      residuals[left] = std::sqrt(crossed_left + 0.5f * penalty);
      residuals[right] = std::sqrt(crossed_right + 0.5f * penalty);
    }
  }
}

double PoseScorer::Cost(const Pose& pose, const FrameTarget& target, const MotionPrior& prior) const {
  std::array<double, kMaxResiduals> residuals;
  return Residuals(pose, target, prior, residuals.data());
}

void PoseScorer::Observe(const Pose& pose, const FrameTarget& target, float memory,
                         BodyAppearance* appearance) const {
  SegmentPoses world_from_segment;
  ForwardKinematics(skeleton_, pose, &world_from_segment);
  ImageCapsules capsules;
  ProjectSolids(camera_, solids_, world_from_segment, &capsules);
  CapsuleQueries queries;
  const int num_queries = PrepareQueries(capsules, &queries);
  // A pixel on an outline may be the background or the segment beside it.
  constexpr float kInset = 1.0f;
  for (int i = 0; i < target.num_cover_samples(); ++i) {
    float along = 0;
    const int front = FrontCapsule(queries, num_queries, target.cover_sample(i), kInset, &along);
    if (front < 0) continue;
    appearance->Observe(static_cast<Segment>(queries[front].segment), RingAt(along), target.cover_colour(i), memory);
  }
}

}  // namespace takeoff::track
