#include "takeoff/pipeline/frame_angles.h"

#include <cmath>

#include "takeoff/body/joint_angles.h"

namespace takeoff::pipeline {

std::map<std::string, double> JointAnglesDegOfFrame(const io::Keypoints3d& keypoints_in_world) {
  const ReportedAnglesDeg angles = JointAnglesDegFromKeypoints(keypoints_in_world);
  std::map<std::string, double> named;
  for (int a = 0; a < kNumReportedAngles; ++a) {
    if (std::isfinite(angles[a])) named[std::string(kReportedAngleNames[a])] = angles[a];
  }
  return named;
}

}  // namespace takeoff::pipeline
