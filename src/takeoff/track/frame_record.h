#pragma once

// A pose as a frame of analysis.json (docs/formats.md): keypoints in 3D and
// in the image, centre of mass, longitudinal principal axis and the reported
// joint angles, all from one forward-kinematics pass.

#include <optional>

#include "takeoff/body/kinematics.h"
#include "takeoff/body/mass_model.h"
#include "takeoff/geom/camera.h"
#include "takeoff/io/analysis_file.h"

namespace takeoff::track {

// Fills the pose fields of `record` (keypoints_2d only when every keypoint
// is in front of the camera). Leaves frame, time, status, confidence and
// phase as they are.
void FillPoseFields(const Skeleton& skeleton, const MassModel& masses, const Camera& camera,
                    const Pose& pose, io::FrameRecord* record);

}  // namespace takeoff::track
