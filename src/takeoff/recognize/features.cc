#include "takeoff/recognize/features.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "takeoff/body/joint_angles.h"
#include "takeoff/core/error.h"
#include "takeoff/core/statistics.h"
#include "takeoff/motion/savitzky_golay.h"

namespace takeoff::recognize {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;
constexpr double kGravity = 9.81;

// Raw channels smoothed together before the features are formed.
enum Raw : int {
  kRawComX = 0,
  kRawComY,
  kRawComZ,
  kRawKnee,
  kRawHip,
  kRawAbduction,
  kRawSplit,
  kRawHipAsymmetry,
  kRawShoulder,
  kRawElbow,
  kRawSomersault,
  kRawTwist,
  kRawSide,
  kRawTrunkUp,
  kRawFoot,
  kRawHand,
  kRawKneeZ,
  kRawAnkleZ,
  kRawAnkleZSpread,
  kNumRaw
};

double Distance(const BodySample& s, Keypoint a, Keypoint b) { return (s.at(a) - s.at(b)).norm(); }

// Leg + trunk + neck-to-head length of one sample, metres.
double BodyLength(const BodySample& s) {
  const double legs = 0.5 * (Distance(s, Keypoint::kLeftAnkle, Keypoint::kLeftKnee) +
                             Distance(s, Keypoint::kLeftKnee, Keypoint::kLeftHip) +
                             Distance(s, Keypoint::kRightAnkle, Keypoint::kRightKnee) +
                             Distance(s, Keypoint::kRightKnee, Keypoint::kRightHip));
  return legs + Distance(s, Keypoint::kPelvis, Keypoint::kNeck) +
         Distance(s, Keypoint::kNeck, Keypoint::kHead);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// A tracker may swap the athlete's left and right from one frame to the next,
// which turns the trunk frame by half a turn about its long axis (a twist of
// 180° in one frame) and turns the pelvis frame that hip flexion is measured
// in. The hip line is kept continuous instead: a frame is relabelled (its
// left and right swapped) wherever its hip line would turn by more than 90°
// from the previous valid frame's, i.e. faster than any twist at these frame
// rates. Which side is left is then decided by the feet, whose labels do
// not matter here: the trunk frame's forward axis must point the way the
// toes do (ankle to toe, both feet together) in most frames, else every
// frame's labels are exchanged. Turns the frames' orientations accordingly
// and returns which frames to relabel.
std::vector<bool> MakeLateralAxisContinuous(
    const BodySeries& series, std::vector<std::optional<Eigen::Quaterniond>>* frames) {
  const Eigen::Quaterniond half_turn(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  std::vector<bool> relabel(frames->size(), false);
  std::optional<Eigen::Vector3d> previous;
  int flipped = 0, total = 0;
  for (size_t f = 0; f < frames->size(); ++f) {
    std::optional<Eigen::Quaterniond>& q = (*frames)[f];
    if (!q) continue;
    const Eigen::Vector3d y = *q * Eigen::Vector3d::UnitY();
    if (previous && y.dot(*previous) < 0.0) {
      *q = (*q * half_turn).normalized();
      relabel[f] = true;
    }
    previous = *q * Eigen::Vector3d::UnitY();
    const BodySample& s = series.samples[f];
    const Eigen::Vector3d toes = s.at(Keypoint::kLeftToe) - s.at(Keypoint::kLeftAnkle) +
                                 s.at(Keypoint::kRightToe) - s.at(Keypoint::kRightAnkle);
    const double along = (*q * Eigen::Vector3d::UnitX()).dot(toes);
    if (along != 0.0) ++total;
    if (along < 0.0) ++flipped;
  }
  if (2 * flipped > total) {
    for (size_t f = 0; f < frames->size(); ++f) {
      if (!(*frames)[f]) continue;
      (*frames)[f] = (*(*frames)[f] * half_turn).normalized();
      relabel[f] = !relabel[f];
    }
  }
  return relabel;
}

// `s` with its left and right keypoints exchanged.
BodySample Relabelled(const BodySample& s) {
  BodySample out = s;
  constexpr std::array<std::pair<Keypoint, Keypoint>, 7> kPairs = {{
      {Keypoint::kLeftHip, Keypoint::kRightHip},
      {Keypoint::kLeftKnee, Keypoint::kRightKnee},
      {Keypoint::kLeftAnkle, Keypoint::kRightAnkle},
      {Keypoint::kLeftToe, Keypoint::kRightToe},
      {Keypoint::kLeftShoulder, Keypoint::kRightShoulder},
      {Keypoint::kLeftElbow, Keypoint::kRightElbow},
      {Keypoint::kLeftWrist, Keypoint::kRightWrist},
  }};
  for (const auto& [l, r] : kPairs) {
    std::swap(out.keypoints_in_world[static_cast<int>(l)],
              out.keypoints_in_world[static_cast<int>(r)]);
  }
  out.world_from_body.reset();
  return out;
}

constexpr std::array<Keypoint, 4> kFeet = {Keypoint::kLeftAnkle, Keypoint::kLeftToe,
                                           Keypoint::kRightAnkle, Keypoint::kRightToe};

}  // namespace

const std::array<std::string_view, kNumFeatures> kFeatureNames = {"com_height",
                                                                  "com_vertical_speed",
                                                                  "com_horizontal_speed",
                                                                  "com_vertical_accel",
                                                                  "trunk_up",
                                                                  "knee_flexion",
                                                                  "hip_flexion",
                                                                  "hip_abduction",
                                                                  "split_angle",
                                                                  "hip_flexion_asymmetry",
                                                                  "shoulder_flexion",
                                                                  "elbow_flexion",
                                                                  "somersault_rate",
                                                                  "twist_rate",
                                                                  "side_rotation_rate",
                                                                  "foot_clearance",
                                                                  "hand_height",
                                                                  "knee_flexion_rate",
                                                                  "hip_flexion_rate",
                                                                  "knee_height",
                                                                  "ankle_height",
                                                                  "ankle_height_spread"};

void FeatureOptions::Check() const {
  CheckOption(smoothing_window_s > 0.0 && std::isfinite(smoothing_window_s), "smoothing_window_s",
              smoothing_window_s, "smoothing_window_s > 0");
}

FeatureSeries ComputeFeatures(const BodySeries& series, const FeatureOptions& options) {
  options.Check();
  CheckOption(series.fps > 0.0 && std::isfinite(series.fps), "fps", series.fps, "fps > 0");
  const int n = series.size();
  FeatureSeries out;
  out.fps = series.fps;
  out.values = Eigen::MatrixXd::Zero(kNumFeatures, n);
  out.valid.assign(n, false);

  // Which frames are usable: valid and with a trunk frame.
  std::vector<std::optional<Eigen::Quaterniond>> world_from_body(n);
  for (int f = 0; f < n; ++f) {
    const BodySample& s = series.samples[f];
    if (!s.valid) continue;
    world_from_body[f] = WorldFromBody(s);
    out.valid[f] = world_from_body[f].has_value();
  }
  const std::vector<bool> relabel = MakeLateralAxisContinuous(series, &world_from_body);
  // The samples as used: left and right consistent over the series.
  auto sample_at = [&](int f, BodySample* scratch) -> const BodySample& {
    if (!relabel[f]) return series.samples[f];
    *scratch = Relabelled(series.samples[f]);
    return *scratch;
  };
  BodySample scratch;
  std::vector<double> lengths;
  std::array<std::vector<double>, 4> foot_heights;
  for (int f = 0; f < n; ++f) {
    if (!out.valid[f]) continue;
    const BodySample& s = sample_at(f, &scratch);
    lengths.push_back(BodyLength(s));
    for (int k = 0; k < 4; ++k) foot_heights[k].push_back(s.at(kFeet[k]).z());
  }
  if (lengths.empty()) return out;
  const double length = std::max(UpperMedian(lengths), 0.1);
  out.body_length_m = length;
  std::array<double, 4> foot_reference{};
  for (int k = 0; k < 4; ++k) foot_reference[k] = Quantile(foot_heights[k], 0.1);

  Eigen::MatrixXd raw = Eigen::MatrixXd::Zero(kNumRaw, n);
  for (int f = 0; f < n; ++f) {
    if (!out.valid[f]) continue;
    const BodySample& s = sample_at(f, &scratch);
    raw.col(f).segment<3>(kRawComX) = s.com_in_world / length;
    const ReportedAnglesDeg a = JointAnglesDegFromKeypoints(s.keypoints_in_world);
    auto mean = [&](ReportedAngle l, ReportedAngle r) {
      const double x = a[static_cast<int>(l)], y = a[static_cast<int>(r)];
      const double m = std::isfinite(x) ? (std::isfinite(y) ? 0.5 * (x + y) : x) : y;
      return std::isfinite(m) ? m * kRadPerDeg : 0.0;
    };
    auto one = [&](ReportedAngle r) {
      const double x = a[static_cast<int>(r)];
      return std::isfinite(x) ? x * kRadPerDeg : 0.0;
    };
    raw(kRawKnee, f) = mean(ReportedAngle::kLeftKneeFlexion, ReportedAngle::kRightKneeFlexion);
    raw(kRawHip, f) = mean(ReportedAngle::kLeftHipFlexion, ReportedAngle::kRightHipFlexion);
    raw(kRawAbduction, f) =
        mean(ReportedAngle::kLeftHipAbduction, ReportedAngle::kRightHipAbduction);
    raw(kRawSplit, f) = one(ReportedAngle::kSplitAngle);
    raw(kRawHipAsymmetry, f) =
        std::abs(one(ReportedAngle::kLeftHipFlexion) - one(ReportedAngle::kRightHipFlexion));
    raw(kRawShoulder, f) =
        mean(ReportedAngle::kLeftShoulderFlexion, ReportedAngle::kRightShoulderFlexion);
    raw(kRawElbow, f) = mean(ReportedAngle::kLeftElbowFlexion, ReportedAngle::kRightElbowFlexion);
    const Eigen::Vector3d trunk = s.at(Keypoint::kNeck) - s.at(Keypoint::kPelvis);
    raw(kRawTrunkUp, f) = trunk.norm() > 1e-6 ? trunk.z() / trunk.norm() : 0.0;
    double foot = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4; ++k) foot = std::min(foot, s.at(kFeet[k]).z() - foot_reference[k]);
    raw(kRawFoot, f) = foot / length;
    raw(kRawHand, f) =
        std::min(s.at(Keypoint::kLeftWrist).z(), s.at(Keypoint::kRightWrist).z()) / length;
    const double pelvis_z = s.at(Keypoint::kPelvis).z();
    raw(kRawKneeZ, f) =
        (0.5 * (s.at(Keypoint::kLeftKnee).z() + s.at(Keypoint::kRightKnee).z()) - pelvis_z) /
        length;
    raw(kRawAnkleZ, f) =
        (0.5 * (s.at(Keypoint::kLeftAnkle).z() + s.at(Keypoint::kRightAnkle).z()) - pelvis_z) /
        length;
    raw(kRawAnkleZSpread, f) = (s.at(Keypoint::kLeftAnkle).z() - s.at(Keypoint::kRightAnkle).z()) /
                               length;  // signed here, magnitude after smoothing

    // Angular velocity of the trunk in its own frame from the neighbouring
    // frames (central where both exist).
    const int prev = f > 0 && out.valid[f - 1] ? f - 1 : f;
    const int next = f + 1 < n && out.valid[f + 1] ? f + 1 : f;
    if (next > prev) {
      const Eigen::Quaterniond relative =
          world_from_body[prev]->conjugate() * *world_from_body[next];
      const Eigen::AngleAxisd aa(relative.normalized());
      const Eigen::Vector3d omega = aa.axis() * aa.angle() * series.fps / (next - prev);
      raw(kRawSomersault, f) =
          -omega.y();                 // body y is the athlete's left: + about it pitches forward
      raw(kRawTwist, f) = omega.z();  // signed here, magnitude after smoothing
      raw(kRawSide, f) = omega.x();
    }
  }

  SavitzkyGolayFilter::Options sg;
  sg.half_window =
      std::max(2, static_cast<int>(std::lround(0.5 * options.smoothing_window_s * series.fps)));
  sg.polynomial_order = 2;
  const SignalDerivatives d = SavitzkyGolayFilter(sg).Apply(raw, out.valid, series.fps);
  const double max_accel = 3.0 * kGravity / length;
  for (int f = 0; f < n; ++f) {
    if (!out.valid[f]) continue;
    auto value = [&](int r) { return d.value(r, f); };
    auto first = [&](int r) { return d.first_valid[f] ? d.first(r, f) : 0.0; };
    auto second = [&](int r) { return d.second_valid[f] ? d.second(r, f) : 0.0; };
    auto col = out.values.col(f);
    col(static_cast<int>(Feature::kComHeight)) = value(kRawComZ);
    col(static_cast<int>(Feature::kComVerticalSpeed)) = first(kRawComZ);
    col(static_cast<int>(Feature::kComHorizontalSpeed)) =
        std::hypot(first(kRawComX), first(kRawComY));
    col(static_cast<int>(Feature::kComVerticalAccel)) =
        std::clamp(second(kRawComZ), -max_accel, max_accel);
    col(static_cast<int>(Feature::kTrunkUp)) = value(kRawTrunkUp);
    col(static_cast<int>(Feature::kKneeFlexion)) = value(kRawKnee);
    col(static_cast<int>(Feature::kHipFlexion)) = value(kRawHip);
    col(static_cast<int>(Feature::kHipAbduction)) = value(kRawAbduction);
    col(static_cast<int>(Feature::kSplitAngle)) = value(kRawSplit);
    col(static_cast<int>(Feature::kHipFlexionAsymmetry)) = value(kRawHipAsymmetry);
    col(static_cast<int>(Feature::kShoulderFlexion)) = value(kRawShoulder);
    col(static_cast<int>(Feature::kElbowFlexion)) = value(kRawElbow);
    col(static_cast<int>(Feature::kSomersaultRate)) = value(kRawSomersault);
    col(static_cast<int>(Feature::kTwistRate)) = std::abs(value(kRawTwist));
    col(static_cast<int>(Feature::kSideRotationRate)) = std::abs(value(kRawSide));
    col(static_cast<int>(Feature::kFootClearance)) = value(kRawFoot);
    col(static_cast<int>(Feature::kHandHeight)) = value(kRawHand);
    col(static_cast<int>(Feature::kKneeFlexionRate)) = first(kRawKnee);
    col(static_cast<int>(Feature::kHipFlexionRate)) = first(kRawHip);
    col(static_cast<int>(Feature::kKneeHeight)) = value(kRawKneeZ);
    col(static_cast<int>(Feature::kAnkleHeight)) = value(kRawAnkleZ);
    col(static_cast<int>(Feature::kAnkleHeightSpread)) = std::abs(value(kRawAnkleZSpread));
  }
  return out;
}

Eigen::MatrixXd ReportedAngleRates(const BodySeries& series, const FeatureOptions& options) {
  options.Check();
  CheckOption(series.fps > 0.0 && std::isfinite(series.fps), "fps", series.fps, "fps > 0");
  const int n = series.size();
  Eigen::MatrixXd angles = Eigen::MatrixXd::Zero(kNumReportedAngles, n);
  Eigen::MatrixXd defined = Eigen::MatrixXd::Zero(kNumReportedAngles, n);
  const std::vector<bool> valid = series.ValidMask();
  for (int f = 0; f < n; ++f) {
    if (!valid[f]) continue;
    const ReportedAnglesDeg a = JointAnglesDegFromKeypoints(series.samples[f].keypoints_in_world);
    for (int k = 0; k < kNumReportedAngles; ++k) {
      if (std::isfinite(a[k])) {
        angles(k, f) = a[k] * kRadPerDeg;
        defined(k, f) = 1.0;
      }
    }
  }
  SavitzkyGolayFilter::Options sg;
  sg.half_window =
      std::max(2, static_cast<int>(std::lround(0.5 * options.smoothing_window_s * series.fps)));
  sg.polynomial_order = 2;
  const SignalDerivatives d = SavitzkyGolayFilter(sg).Apply(angles, valid, series.fps);
  Eigen::MatrixXd rates = Eigen::MatrixXd::Zero(kNumReportedAngles, n);
  for (int f = 0; f < n; ++f) {
    if (!valid[f] || !d.first_valid[f]) continue;
    for (int k = 0; k < kNumReportedAngles; ++k) {
      if (defined(k, f) > 0.0) rates(k, f) = d.first(k, f);
    }
  }
  return rates;
}

}  // namespace takeoff::recognize
