#include "takeoff/biomech/body_inertia.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "takeoff/body/skeleton.h"
#include "takeoff/core/check.h"
#include "takeoff/core/error.h"
#include "takeoff/core/statistics.h"

namespace takeoff {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Any unit vector perpendicular to unit `u`.
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& u) {
  const Eigen::Vector3d other =
      std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return u.cross(other).normalized();
}

// A rotation matrix whose z column is unit `u`.
Eigen::Matrix3d FrameAlong(const Eigen::Vector3d& u) {
  const Eigen::Vector3d x = Perpendicular(u);
  Eigen::Matrix3d frame;
  frame << x, u.cross(x), u;
  return frame;
}

// Rotation vector (axis · angle) of a rotation matrix.
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.axis() * aa.angle();
}

}  // namespace

void BodyInertiaOptions::Check() const {
  CheckOption(mass_kg > 0.0 && std::isfinite(mass_kg), "mass_kg", mass_kg, "mass_kg > 0");
}

const char* FlightShapeName(FlightShape shape) {
  switch (shape) {
    case FlightShape::kTuck:
      return "tuck";
    case FlightShape::kPike:
      return "pike";
    case FlightShape::kLayout:
      return "layout";
  }
  return "?";
}

KeypointMassModel::KeypointMassModel(const BodyInertiaOptions& options) {
  options.Check();
  mass_kg_ = options.mass_kg;
  const Athlete athlete = Athlete::Default(options.sex);
  const BodyDimensions d = DefaultDimensions(athlete);
  auto dim = [&](Dimension x) { return d[static_cast<int>(x)]; };
  const auto table = SegmentInertiaTable(options.sex);
  auto fractions = [&](takeoff::Segment s) -> const SegmentInertiaFractions& {
    return table[static_cast<int>(s)];
  };
  // Pelvis → neck keypoint (the shoulder midpoint) in the zero pose.
  const double lower = dim(Dimension::kLowerTrunkLength);
  const double upper = dim(Dimension::kUpperTrunkLength);
  const double drop = dim(Dimension::kShoulderDrop);
  const double trunk = lower + upper - drop;
  const double neck = dim(Dimension::kNeckLength);
  const double head = dim(Dimension::kHeadLength);
  const double neck_to_head_keypoint = drop + neck + 0.5 * head;
  const double foot = dim(Dimension::kFootLength);
  const double ankle = dim(Dimension::kAnkleHeight);
  const double ankle_to_toe = std::hypot((1.0 - kHeelFractionOfFoot) * foot, ankle);

  int i = 0;
  auto add = [&](takeoff::Segment s, Keypoint proximal, Keypoint distal, double com_fraction,
                 double length_scale, bool trunk_frame) {
    const SegmentInertiaFractions& f = fractions(s);
    Segment& seg = segments_[i++];
    seg.proximal = proximal;
    seg.distal = distal;
    seg.mass = f.mass_fraction * mass_kg_;
    seg.com_fraction = com_fraction;
    seg.rg = f.rg;
    seg.trunk = trunk_frame;
    seg.length_scale = length_scale;
    return &seg;
  };
  using S = takeoff::Segment;
  using K = Keypoint;
  add(S::kHead, K::kNeck, K::kHead,
      (drop + neck + fractions(S::kHead).com_fraction * head) / neck_to_head_keypoint,
      head / neck_to_head_keypoint, true);
  add(S::kLowerTrunk, K::kPelvis, K::kNeck, fractions(S::kLowerTrunk).com_fraction * lower / trunk,
      lower / trunk, true);
  add(S::kUpperTrunk, K::kPelvis, K::kNeck,
      (lower + fractions(S::kUpperTrunk).com_fraction * upper) / trunk, upper / trunk, true);
  for (const bool left : {true, false}) {
    add(left ? S::kLeftUpperArm : S::kRightUpperArm, left ? K::kLeftShoulder : K::kRightShoulder,
        left ? K::kLeftElbow : K::kRightElbow,
        fractions(left ? S::kLeftUpperArm : S::kRightUpperArm).com_fraction, 1.0, false);
    add(left ? S::kLeftForearm : S::kRightForearm, left ? K::kLeftElbow : K::kRightElbow,
        left ? K::kLeftWrist : K::kRightWrist,
        fractions(left ? S::kLeftForearm : S::kRightForearm).com_fraction, 1.0, false);
    // The hand continues the forearm's line beyond the wrist.
    const double hand_ratio = dim(Dimension::kHandLength) / dim(Dimension::kForearmLength);
    Segment* hand = add(left ? S::kLeftHand : S::kRightHand, left ? K::kLeftElbow : K::kRightElbow,
                        left ? K::kLeftWrist : K::kRightWrist,
                        fractions(left ? S::kLeftHand : S::kRightHand).com_fraction, hand_ratio,
                        false);
    hand->extended = true;
    hand->extension = hand_ratio;
    add(left ? S::kLeftThigh : S::kRightThigh, left ? K::kLeftHip : K::kRightHip,
        left ? K::kLeftKnee : K::kRightKnee,
        fractions(left ? S::kLeftThigh : S::kRightThigh).com_fraction, 1.0, false);
    add(left ? S::kLeftShank : S::kRightShank, left ? K::kLeftKnee : K::kRightKnee,
        left ? K::kLeftAnkle : K::kRightAnkle,
        fractions(left ? S::kLeftShank : S::kRightShank).com_fraction, 1.0, false);
    // Foot: de Leva's heel → toe tip; the heel lies behind the ankle.
    const double foot_com = fractions(left ? S::kLeftFoot : S::kRightFoot).com_fraction;
    add(left ? S::kLeftFoot : S::kRightFoot, left ? K::kLeftAnkle : K::kRightAnkle,
        left ? K::kLeftToe : K::kRightToe,
        std::max(0.0, (foot_com - kHeelFractionOfFoot) / (1.0 - kHeelFractionOfFoot)),
        foot / ankle_to_toe, false);
  }
  TAKEOFF_CHECK(i == kNumInertiaSegments);
}

BodyInertia KeypointMassModel::Inertia(const BodySample& sample) const {
  BodyInertia result;
  if (!sample.valid) return result;
  const std::optional<Eigen::Quaterniond> world_from_body = WorldFromBody(sample);
  if (!world_from_body) return result;
  const Eigen::Matrix3d trunk_frame = world_from_body->toRotationMatrix();
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumInertiaSegments; ++i) {
    const Segment& seg = segments_[i];
    const Eigen::Vector3d p = sample.at(seg.proximal);
    const Eigen::Vector3d line = sample.at(seg.distal) - p;
    const double distance = line.norm();
    if (!std::isfinite(distance)) return result;
    const Eigen::Vector3d u =
        distance > 1e-9 ? Eigen::Vector3d(line / distance) : Eigen::Vector3d(trunk_frame.col(2));
    const double length = distance * seg.length_scale;
    Eigen::Vector3d com;
    if (seg.extended) {
      com = sample.at(seg.distal) + u * (seg.com_fraction * length);
    } else {
      com = p + line * seg.com_fraction;
    }
    Eigen::Matrix3d frame;
    Eigen::Vector3d moments;
    const Eigen::Vector3d radii = seg.rg * length;
    if (seg.trunk) {
      // Trunk frame x forward (frontal normal: rg.y), y lateral (sagittal normal: rg.x).
      frame = trunk_frame;
      moments << radii.y() * radii.y(), radii.x() * radii.x(), radii.z() * radii.z();
    } else {
      frame = FrameAlong(u);
      const double transverse = 0.5 * (radii.x() + radii.y());
      moments << transverse * transverse, transverse * transverse, radii.z() * radii.z();
    }
    result.segment_com[i] = com;
    result.segment_frame[i] = frame;
    result.segment_inertia[i] = frame * (seg.mass * moments).asDiagonal() * frame.transpose();
    weighted += seg.mass * com;
  }
  result.com_in_world = weighted / mass_kg_;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (int i = 0; i < kNumInertiaSegments; ++i) {
    const Eigen::Vector3d r = result.segment_com[i] - result.com_in_world;
    inertia += result.segment_inertia[i] +
               segments_[i].mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  result.inertia_about_com = inertia;
  result.valid = true;
  return result;
}

std::optional<Eigen::Vector3d> KeypointMassModel::AngularMomentum(const BodySample& a,
                                                                  const BodySample& b) const {
  const double dt = b.time_s - a.time_s;
  if (!(dt > 0.0)) return std::nullopt;
  const BodyInertia ia = Inertia(a);
  const BodyInertia ib = Inertia(b);
  if (!ia.valid || !ib.valid) return std::nullopt;
  // Whole-body turn a → b: mass-weighted Kabsch on the segment COMs, with
  // each segment's own second moments so a nearly straight body still
  // fixes its turn about its long axis.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (int i = 0; i < kNumInertiaSegments; ++i) {
    const double m = segments_[i].mass;
    covariance += m * (ib.segment_com[i] - ib.com_in_world) *
                  (ia.segment_com[i] - ia.com_in_world).transpose();
    // Second moments (trace/2·1 − I) of each segment, carried by its frame.
    const Eigen::Matrix3d ja = 0.5 * ia.segment_inertia[i].trace() * Eigen::Matrix3d::Identity() -
                               ia.segment_inertia[i];
    if (segments_[i].trunk) {
      covariance += ib.segment_frame[i] * ia.segment_frame[i].transpose() * ja;
    } else {
      // A limb's frame is known only up to a turn about its line: only the
      // second moment along its line, ∫(r·u)² dm, carries over.
      const Eigen::Vector3d ua = ia.segment_frame[i].col(2);
      const Eigen::Vector3d ub = ib.segment_frame[i].col(2);
      covariance += ua.dot(ja * ua) * ub * ua.transpose();
    }
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d correction = Eigen::Matrix3d::Identity();
  correction(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d b_from_a = svd.matrixU() * correction * svd.matrixV().transpose();
  const Eigen::AngleAxisd turn(b_from_a);
  const Eigen::Vector3d omega = turn.axis() * (turn.angle() / dt);
  // Half-way frame: a turned forward by half, b turned back by half.
  const Eigen::Matrix3d forward = Eigen::AngleAxisd(0.5 * turn.angle(), turn.axis()).toRotationMatrix();
  const Eigen::Matrix3d back = forward.transpose();
  Eigen::Matrix3d inertia_mid = Eigen::Matrix3d::Zero();
  Eigen::Vector3d shape_momentum = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumInertiaSegments; ++i) {
    const Segment& seg = segments_[i];
    const Eigen::Vector3d qa = forward * (ia.segment_com[i] - ia.com_in_world);
    const Eigen::Vector3d qb = back * (ib.segment_com[i] - ib.com_in_world);
    const Eigen::Vector3d mid = 0.5 * (qa + qb);
    const Eigen::Vector3d velocity = (qb - qa) / dt;
    const Eigen::Matrix3d own =
        0.5 * (forward * ia.segment_inertia[i] * back + back * ib.segment_inertia[i] * forward);
    inertia_mid += own + seg.mass * (mid.squaredNorm() * Eigen::Matrix3d::Identity() -
                                     mid * mid.transpose());
    shape_momentum += seg.mass * mid.cross(velocity);
    // The segment's own turn left after the whole body's.
    Eigen::Vector3d own_omega;
    if (seg.trunk) {
      own_omega = RotationVector((back * ib.segment_frame[i]) *
                                 (forward * ia.segment_frame[i]).transpose()) /
                  dt;
    } else {
      const Eigen::Vector3d ua = forward * ia.segment_frame[i].col(2);
      const Eigen::Vector3d ub = back * ib.segment_frame[i].col(2);
      const Eigen::Vector3d cross = ua.cross(ub);
      const double sine = cross.norm();
      own_omega = sine > 1e-12 ? Eigen::Vector3d(cross / sine * std::atan2(sine, ua.dot(ub)) / dt)
                               : Eigen::Vector3d::Zero();
    }
    shape_momentum += own * own_omega;
  }
  return Eigen::Vector3d(inertia_mid * omega + shape_momentum);
}

SegmentLengths SegmentLengthsOf(const BodySample& s) {
  auto dist = [&](Keypoint a, Keypoint b) { return (s.at(a) - s.at(b)).norm(); };
  auto pair = [&](Keypoint la, Keypoint lb, Keypoint ra, Keypoint rb) {
    return 0.5 * (dist(la, lb) + dist(ra, rb));
  };
  using K = Keypoint;
  SegmentLengths l;
  l.trunk = dist(K::kPelvis, K::kNeck);
  l.head = dist(K::kNeck, K::kHead);
  l.hip_width = dist(K::kLeftHip, K::kRightHip);
  l.shoulder_width = dist(K::kLeftShoulder, K::kRightShoulder);
  l.thigh = pair(K::kLeftHip, K::kLeftKnee, K::kRightHip, K::kRightKnee);
  l.shank = pair(K::kLeftKnee, K::kLeftAnkle, K::kRightKnee, K::kRightAnkle);
  l.foot = pair(K::kLeftAnkle, K::kLeftToe, K::kRightAnkle, K::kRightToe);
  l.upper_arm = pair(K::kLeftShoulder, K::kLeftElbow, K::kRightShoulder, K::kRightElbow);
  l.forearm = pair(K::kLeftElbow, K::kLeftWrist, K::kRightElbow, K::kRightWrist);
  return l;
}

std::optional<SegmentLengths> MedianSegmentLengths(const BodySeries& series, int first, int last) {
  std::vector<SegmentLengths> all;
  for (int f = std::max(first, 0); f <= std::min(last, series.size() - 1); ++f) {
    if (series.samples[f].valid) all.push_back(SegmentLengthsOf(series.samples[f]));
  }
  if (all.empty()) return std::nullopt;
  auto median = [&](double SegmentLengths::*field) {
    std::vector<double> v;
    v.reserve(all.size());
    for (const SegmentLengths& l : all) v.push_back(l.*field);
    return UpperMedian(v);
  };
  SegmentLengths l;
  for (double SegmentLengths::*field :
       {&SegmentLengths::trunk, &SegmentLengths::head, &SegmentLengths::hip_width,
        &SegmentLengths::shoulder_width, &SegmentLengths::thigh, &SegmentLengths::shank,
        &SegmentLengths::foot, &SegmentLengths::upper_arm, &SegmentLengths::forearm}) {
    l.*field = median(field);
  }
  return l;
}

BodySample FlightShapePose(FlightShape shape, const SegmentLengths& l) {
  using K = Keypoint;
  BodySample s;
  s.valid = true;
  s.world_from_body = Eigen::Quaterniond::Identity();
  auto at = [&](K k) -> Eigen::Vector3d& { return s.keypoints_in_world[static_cast<int>(k)]; };
  // Sagittal directions: angle 0 = straight down, positive = forward and up.
  auto down = [](double angle) { return Eigen::Vector3d(std::sin(angle), 0.0, -std::cos(angle)); };
  double hip_flexion = 0.0, knee_flexion = 0.0;
  switch (shape) {
    case FlightShape::kTuck:
      hip_flexion = 130.0 * kDegToRad;
      knee_flexion = 140.0 * kDegToRad;
      break;
    case FlightShape::kPike:
      hip_flexion = 135.0 * kDegToRad;
      break;
    case FlightShape::kLayout:
      break;
  }
  at(K::kPelvis) = Eigen::Vector3d::Zero();
  at(K::kNeck) = Eigen::Vector3d(0.0, 0.0, l.trunk);
  at(K::kHead) = Eigen::Vector3d(0.0, 0.0, l.trunk + l.head);
  for (const bool left : {true, false}) {
    const double side = left ? 1.0 : -1.0;
    const Eigen::Vector3d hip(0.0, side * 0.5 * l.hip_width, 0.0);
    const Eigen::Vector3d knee = hip + l.thigh * down(hip_flexion);
    const Eigen::Vector3d shank_direction = down(hip_flexion - knee_flexion);
    const Eigen::Vector3d ankle = knee + l.shank * shank_direction;
    const Eigen::Vector3d toe = ankle + l.foot * shank_direction;  // pointed
    at(left ? K::kLeftHip : K::kRightHip) = hip;
    at(left ? K::kLeftKnee : K::kRightKnee) = knee;
    at(left ? K::kLeftAnkle : K::kRightAnkle) = ankle;
    at(left ? K::kLeftToe : K::kRightToe) = toe;
    const Eigen::Vector3d shoulder(0.0, side * 0.5 * l.shoulder_width, l.trunk);
    Eigen::Vector3d elbow, wrist;
    if (shape == FlightShape::kLayout) {
      elbow = shoulder + l.upper_arm * down(0.0);
      wrist = elbow + l.forearm * down(0.0);
    } else {
      // Hands on the shins (tuck) or at the knees (pike), in the shoulder's
      // sagittal plane; the elbow bends outwards when the target is near.
      Eigen::Vector3d target =
          shape == FlightShape::kTuck ? Eigen::Vector3d(knee + 0.3 * l.shank * shank_direction)
                                      : knee;
      target.y() = shoulder.y();
      const Eigen::Vector3d reach = target - shoulder;
      const double distance = reach.norm();
      const Eigen::Vector3d u = reach / distance;
      if (distance >= l.upper_arm + l.forearm) {
        elbow = shoulder + l.upper_arm * u;
        wrist = elbow + l.forearm * u;
      } else {
        const double along = (l.upper_arm * l.upper_arm - l.forearm * l.forearm +
                              distance * distance) /
                             (2.0 * distance);
        const double out = std::sqrt(std::max(0.0, l.upper_arm * l.upper_arm - along * along));
        elbow = shoulder + along * u + out * Eigen::Vector3d(0.0, side, 0.0);
        wrist = target;
      }
    }
    at(left ? K::kLeftShoulder : K::kRightShoulder) = shoulder;
    at(left ? K::kLeftElbow : K::kRightElbow) = elbow;
    at(left ? K::kLeftWrist : K::kRightWrist) = wrist;
  }
  return s;
}

}  // namespace takeoff
