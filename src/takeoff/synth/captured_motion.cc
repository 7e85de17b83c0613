#include "takeoff/synth/captured_motion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace takeoff::synth {
namespace {

constexpr double kContactHeight = 0.12;  // metres above the floor (the lowest point of the take)
constexpr double kContactSpeed = 0.8;    // m/s: a low point slower than this is on the floor
constexpr double kMinFlight = 0.15;      // seconds (shorter hops are rebounds)
constexpr double kLandingPhase = 0.35;   // seconds after touch-down
constexpr double kApproachSpeed = 1.0;   // m/s of horizontal COM speed

// Heels, toes and fingertips: the points that can touch the floor.
std::array<Eigen::Vector3d, 6> ContactPoints(const Skeleton& skeleton, const Pose& pose) {
  const SegmentPoses segments = ForwardKinematics(skeleton, pose);
  const auto [heel, toe] = SolePointsInFoot(skeleton);
  return {PointInWorld(segments, Segment::kLeftFoot, heel),
          PointInWorld(segments, Segment::kLeftFoot, toe),
          PointInWorld(segments, Segment::kRightFoot, heel),
          PointInWorld(segments, Segment::kRightFoot, toe),
          PointInWorld(segments, Segment::kLeftHand, skeleton.geometry(Segment::kLeftHand).spine_end),
          PointInWorld(segments, Segment::kRightHand, skeleton.geometry(Segment::kRightHand).spine_end)};
}

}  // namespace

CapturedMotion::CapturedMotion(RetargetedMotion retargeted, const Skeleton& skeleton,
                               const MassModel& masses, const Eigen::Vector2d& centre_xy,
                               io::Skill skill)
    : retargeted_(std::move(retargeted)), skeleton_(skeleton), masses_(masses), skill_(skill) {
  const int n = static_cast<int>(retargeted_.poses.size());
  const double dt = retargeted_.frame_time_s;
  // Placement: the lowest point of the whole take on the floor.
  std::vector<std::array<Eigen::Vector3d, 6>> points(n);
  Eigen::Vector2d mean_xy = Eigen::Vector2d::Zero();
  double lowest = std::numeric_limits<double>::max();
  for (int i = 0; i < n; ++i) {
    mean_xy += retargeted_.poses[i].root_position.head<2>() / n;
    points[i] = ContactPoints(skeleton_, retargeted_.poses[i]);
    for (const auto& p : points[i]) lowest = std::min(lowest, p.z());
  }
  offset_ = Eigen::Vector3d(centre_xy.x() - mean_xy.x(), centre_xy.y() - mean_xy.y(), -lowest);
  com_.resize(n);
  for (int i = 0; i < n; ++i) {
    Pose pose = retargeted_.poses[i];
    pose.root_position += offset_;
    com_[i] = masses_.CenterOfMass(ForwardKinematics(skeleton_, pose));
  }
  // Contact: a heel, toe or fingertip that is low and (nearly) still. The
  // stillness margin, speed_margin_[i] = kContactSpeed - slowest low point's
  // speed, changes sign at take-off and landing and is interpolated there.
  std::vector<double> margin(n, -1.0);
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - 1), b = std::min(n - 1, i + 1);
    for (int p = 0; p < 6; ++p) {
      if (points[i][p].z() - lowest > kContactHeight) continue;
      const double speed = (points[b][p] - points[a][p]).norm() / (std::max(1, b - a) * dt);
      margin[i] = std::max(margin[i], kContactSpeed - speed);
    }
  }
  contact_height_ = margin;  // > 0 means contact
  auto crossing = [&](int a, int b) {
    const double ma = margin[a], mb = margin[b];
    const double w = std::abs(mb - ma) > 1e-12 ? ma / (ma - mb) : 0.5;
    return (a + std::clamp(w, 0.0, 1.0) * (b - a)) * dt;
  };
  for (int i = 1; i < n; ++i) {
    if (margin[i] > 0 || margin[i - 1] <= 0) continue;
    int j = i;
    while (j + 1 < n && margin[j + 1] <= 0) ++j;
    if (j + 1 < n && (j - i + 1) * dt >= kMinFlight) {
      flights_.push_back({i, j, crossing(i - 1, i), crossing(j, j + 1)});
    }
    i = j;
  }
  // Phases per sample.
  phase_.assign(n, io::Phase::kStand);
  for (int i = 1; i < n; ++i) {
    const double speed = (com_[i] - com_[i - 1]).head<2>().norm() / dt;
    if (speed > kApproachSpeed) phase_[i] = io::Phase::kApproach;
  }
  for (const Flight& f : flights_) {
    for (int i = f.first; i <= f.last; ++i) phase_[i] = io::Phase::kFlight;
    for (int i = f.last + 1; i < n && (i - f.last) * dt <= kLandingPhase; ++i) {
      phase_[i] = io::Phase::kLanding;
    }
    // Push: from the lowest COM in the 0.6 s before take-off; crouch: the
    // descent before it.
    int bottom = f.first - 1;
    for (int i = f.first - 1; i >= 0 && (f.first - i) * dt <= 0.6; --i) {
      if (phase_[i] == io::Phase::kFlight || phase_[i] == io::Phase::kLanding) break;
      if (com_[i].z() < com_[bottom].z()) bottom = i;
    }
    for (int i = bottom; i < f.first; ++i) phase_[i] = io::Phase::kTakeoff;
    for (int i = bottom - 1; i > 0 && com_[i].z() > com_[i + 1].z(); --i) {
      if (phase_[i] != io::Phase::kStand && phase_[i] != io::Phase::kApproach) break;
      phase_[i] = io::Phase::kCrouch;
    }
  }
}

Pose CapturedMotion::PoseAt(double t) const {
  Pose pose = retargeted_.PoseAt(t);
  pose.root_position += offset_;
  return pose;
}

io::Phase CapturedMotion::PhaseAt(double t) const {
  const int i = std::clamp(static_cast<int>(std::lround(t / retargeted_.frame_time_s)), 0,
                           static_cast<int>(phase_.size()) - 1);
  return phase_[i];
}

Eigen::Vector2d CapturedMotion::Travel() const {
  return (retargeted_.poses.back().root_position - retargeted_.poses.front().root_position).head<2>();
}

std::vector<io::JumpRecord> CapturedMotion::TruthJumps(double fps, int frames) const {
  const double dt = retargeted_.frame_time_s;
  std::vector<io::JumpRecord> jumps;
  for (const Flight& f : flights_) {
    io::JumpRecord jump;
    jump.skill = skill_;
    jump.skill_confidence = 1.0;
    jump.takeoff_time_s = f.takeoff_time;
    jump.landing_time_s = f.landing_time;
    jump.flight_time_s = f.landing_time - f.takeoff_time;
    jump.takeoff_frame = static_cast<int64_t>(std::ceil(f.takeoff_time * fps)) - 1;
    jump.landing_frame = static_cast<int64_t>(std::ceil(f.landing_time * fps));
    int start = f.first - 1;
    while (start > 0 && phase_[start - 1] != io::Phase::kStand && phase_[start - 1] != io::Phase::kLanding) --start;
    jump.start_frame = static_cast<int64_t>(std::llround(start * dt * fps));
    jump.end_frame = std::min<int64_t>(frames - 1, std::llround((f.last * dt + kLandingPhase) * fps));
    // A contact shorter than a video frame between two flights: the frames
    // of the two jumps must not interleave.
    if (!jumps.empty()) {
      jump.takeoff_frame = std::max(jump.takeoff_frame, jumps.back().landing_frame);
      jump.landing_frame = std::max(jump.landing_frame, jump.takeoff_frame);
      jump.start_frame = std::max(jump.start_frame, jumps.back().landing_frame);
    }
    jump.start_frame = std::min(jump.start_frame, jump.takeoff_frame);
    jump.end_frame = std::max(jump.end_frame, std::min<int64_t>(frames - 1, jump.landing_frame));
    // Ballistic fit with g fixed over the samples of the flight.
    const int m = f.last - f.first + 1;
    Eigen::MatrixXd a(m, 2);
    Eigen::VectorXd bz(m), bx(m), by(m);
    for (int k = 0; k < m; ++k) {
      const int i = f.first + k;
      const double tau = i * dt - f.takeoff_time;
      a.row(k) << 1.0, tau;
      bz[k] = com_[i].z() + 0.5 * kGravity * tau * tau;
      bx[k] = com_[i].x();
      by[k] = com_[i].y();
    }
    const auto qr = a.colPivHouseholderQr();
    const Eigen::Vector2d fz = qr.solve(bz), fx = qr.solve(bx), fy = qr.solve(by);
    const Eigen::Vector3d v(fx[1], fy[1], fz[1]);
    const Eigen::Vector3d com_takeoff(fx[0], fy[0], fz[0]);
    const Eigen::Vector3d com_landing(fx[0] + fx[1] * jump.flight_time_s, fy[0] + fy[1] * jump.flight_time_s,
                                      fz[0] + fz[1] * jump.flight_time_s -
                                          0.5 * kGravity * jump.flight_time_s * jump.flight_time_s);
    jump.takeoff_velocity_mps = v;
    jump.takeoff_speed_mps = v.norm();
    jump.takeoff_angle_deg = RadToDeg(std::atan2(v.z(), v.head<2>().norm()));
    double peak = com_[f.first].z();
    for (int i = f.first; i <= f.last; ++i) peak = std::max(peak, com_[i].z());
    jump.com_peak_height_m = peak;
    jump.height_m = peak - com_takeoff.z();
    jump.height_from_flight_time_m = kGravity * jump.flight_time_s * jump.flight_time_s / 8;
    jump.distance_m = (com_landing - com_takeoff).head<2>().norm();
    const Eigen::Vector2d rotation = IntegratedRotation(*this, f.takeoff_time, f.landing_time);
    jump.somersault_deg = RadToDeg(rotation[0]);
    jump.twist_deg = RadToDeg(rotation[1]);
    jump.max_split_deg = MaxSplitDeg(*this, skeleton_, f.takeoff_time, f.landing_time);
    const Keypoints k = KeypointsFromPose(skeleton_, PoseAt(f.takeoff_time - dt));
    jump.base_of_support_at_takeoff_m =
        (k[static_cast<int>(Keypoint::kLeftAnkle)] - k[static_cast<int>(Keypoint::kRightAnkle)]).head<2>().norm();
    jump.what_if = SameSpeedWhatIf(v.norm(), com_takeoff.z(), com_landing.z());
    jumps.push_back(jump);
  }
  return jumps;
}

}  // namespace takeoff::synth
