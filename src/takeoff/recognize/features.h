#pragma once

// Per-frame features for skill recognition, from the 3D body data alone.
//
// Every feature is invariant to the athlete's heading in the world (it is a
// height, a speed magnitude, an angle between body parts, or a rate about a
// body axis) and to the athlete's left/right (left and right limbs are
// averaged, twist is a magnitude), and lengths are divided by the body
// length L of the series (the median over valid frames of leg + trunk +
// neck-to-head length, about 0.85 of stature), so that a 1.2 m child and a
// 1.9 m adult doing the same skill give the same features. The floor is
// z = 0 of the world frame (docs/formats.md), whatever the camera.
//
// Derivatives use a Savitzky-Golay filter whose window is a fixed time
// (about 0.25 s), so 30 and 60 fps give the same features. A lost frame has
// no features (valid = false); nothing is differentiated across it.

#include <Eigen/Core>
#include <array>
#include <string_view>
#include <vector>

#include "takeoff/motion/body_sample.h"

namespace takeoff::recognize {

// The features, in row order of FeatureSeries::values.
enum class Feature : int {
  kComHeight = 0,        // COM height / L
  kComVerticalSpeed,     // d(COM z)/dt / L, 1/s
  kComHorizontalSpeed,   // |horizontal COM velocity| / L, 1/s
  kComVerticalAccel,     // d²(COM z)/dt² / L, 1/s² (clamped to ±3 g / L)
  kTrunkUp,              // z component of unit(neck - pelvis): 1 upright, -1 upside down
  kKneeFlexion,          // mean of both knees, rad
  kHipFlexion,           // mean of both hips, rad
  kHipAbduction,         // mean of both hips, rad
  kSplitAngle,           // angle between the thighs, rad
  kHipFlexionAsymmetry,  // |left - right hip flexion|, rad (a split leap's front/back legs)
  kShoulderFlexion,      // mean of both shoulders, rad
  kElbowFlexion,         // mean of both elbows, rad
  kSomersaultRate,       // trunk angular velocity about its lateral axis, rad/s, + backward
  kTwistRate,            // |angular velocity about the trunk's long axis|, rad/s
  kSideRotationRate,     // |angular velocity about the trunk's forward axis|, rad/s (cartwheel)
  kFootClearance,        // lowest foot keypoint above its standing height, / L
  kHandHeight,           // lowest wrist height / L
  kKneeFlexionRate,      // d(knee flexion)/dt, rad/s
  kHipFlexionRate,       // d(hip flexion)/dt, rad/s
  // Heights of the legs' joints above the pelvis (world z, / L): vertical
  // differences lie in the image of any level camera, so a tracker that errs
  // mostly in depth measures them well; they tell a tucked or piked body
  // (knees or feet up near the hips) from a straight one.
  kKneeHeight,         // mean knee z - pelvis z, / L
  kAnkleHeight,        // mean ankle z - pelvis z, / L
  kAnkleHeightSpread,  // |left ankle z - right ankle z| / L
};
inline constexpr int kNumFeatures = 22;

// Names of the features, in Feature order (for model files and reports).
extern const std::array<std::string_view, kNumFeatures> kFeatureNames;

// Options of ComputeFeatures().
struct FeatureOptions {
  double smoothing_window_s = 0.25;  // Savitzky-Golay window length, seconds; > 0
  void Check() const;                // throws InvalidOptions naming the field
};

// Features of a whole series: column f is frame f.
struct FeatureSeries {
  double fps = 30.0;
  double body_length_m = 0.0;  // L, the normaliser (0 when no frame was valid)
  Eigen::MatrixXd values;      // kNumFeatures × frames; columns of invalid frames are 0
  std::vector<bool> valid;     // the frame has features
  int size() const { return static_cast<int>(valid.size()); }
};

// Features of every frame of `series`. Throws InvalidOptions on bad options
// or fps <= 0.
FeatureSeries ComputeFeatures(const BodySeries& series, const FeatureOptions& options = {});

// Time derivatives of the reported joint angles (body/joint_angles.h, in
// ReportedAngle order), rad/s: kNumReportedAngles × frames, zero where a
// frame is lost or its angle undefined. For the motion prior.
Eigen::MatrixXd ReportedAngleRates(const BodySeries& series, const FeatureOptions& options = {});

}  // namespace takeoff::recognize
