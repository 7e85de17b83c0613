#include "takeoff/eval/flexion_angles.h"

#include <cmath>

#include "takeoff/body/joint_angles.h"

namespace takeoff::eval {

FlexionAnglesDeg FlexionAnglesFromKeypoints(const io::Keypoints3d& keypoints_in_world) {
  const ReportedAnglesDeg all = JointAnglesDegFromKeypoints(keypoints_in_world);
  const auto get = [&](ReportedAngle angle) { return all[static_cast<int>(angle)]; };
  FlexionAnglesDeg angles{};
  angles[static_cast<int>(AngleFamily::kKnee)] = {get(ReportedAngle::kLeftKneeFlexion),
                                                  get(ReportedAngle::kRightKneeFlexion)};
  angles[static_cast<int>(AngleFamily::kHip)] = {get(ReportedAngle::kLeftHipFlexion),
                                                 get(ReportedAngle::kRightHipFlexion)};
  angles[static_cast<int>(AngleFamily::kElbow)] = {get(ReportedAngle::kLeftElbowFlexion),
                                                   get(ReportedAngle::kRightElbowFlexion)};
  angles[static_cast<int>(AngleFamily::kShoulder)] = {get(ReportedAngle::kLeftShoulderFlexion),
                                                      get(ReportedAngle::kRightShoulderFlexion)};
  return angles;
}

double AngleDifferenceDeg(double a_deg, double b_deg) {
  double d = std::fmod(a_deg - b_deg, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d < -180.0) d += 360.0;
  return d;
}

}  // namespace takeoff::eval
