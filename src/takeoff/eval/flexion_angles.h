#pragma once

// The four joint-angle families that `takeoff eval` compares (knee, hip,
// elbow and shoulder flexion, left and right), computed by eval itself from
// the 17 world keypoints of both files so that truth and result use one
// definition. They are body/joint_angles.h's JointAnglesDegFromKeypoints
// (docs/eval.md):
//   trunk frame: z_t = unit(neck - pelvis); x_t = unit(r_hip - l_hip without
//     its z_t part) (athlete's right); y_t = z_t x x_t (anterior);
//   knee / elbow flexion: 180 - inner angle at the joint (0 = straight);
//   hip / shoulder flexion: angle of the thigh (hip -> knee) / upper arm
//     (shoulder -> elbow) projected on the sagittal plane, measured from -z_t
//     towards +y_t (positive forward); hip in (-180, 180], shoulder in (-90, 270].
// Degenerate keypoints (coincident points) never give NaN.

#include <array>

#include "takeoff/io/analysis_file.h"

namespace takeoff::eval {

// The compared angle families.
enum class AngleFamily : int { kKnee = 0, kHip, kElbow, kShoulder };
// Number of angle families.
inline constexpr int kNumAngleFamilies = 4;

// Angles in degrees, [family][side] with side 0 = left, 1 = right.
using FlexionAnglesDeg = std::array<std::array<double, 2>, kNumAngleFamilies>;

// The eight flexion angles of one frame's world keypoints.
FlexionAnglesDeg FlexionAnglesFromKeypoints(const io::Keypoints3d& keypoints_in_world);

// Smallest signed difference a - b of two angles in degrees, in [-180, 180].
double AngleDifferenceDeg(double a_deg, double b_deg);

}  // namespace takeoff::eval
