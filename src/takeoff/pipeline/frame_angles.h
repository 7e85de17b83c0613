#pragma once

// Reported joint angles of one frame (formats.md joint_angles_deg) from its
// world keypoints, via body/joint_angles.h. A header of its own because
// body/ and motion/ both declare takeoff::Keypoint and cannot meet in one
// translation unit.

#include <map>
#include <string>

#include "takeoff/io/analysis_file.h"

namespace takeoff::pipeline {

// Every finite reported angle, degrees, keyed by its formats.md name.
std::map<std::string, double> JointAnglesDegOfFrame(const io::Keypoints3d& keypoints_in_world);

}  // namespace takeoff::pipeline
