#include "takeoff/track/frame_record.h"

#include <string>

#include "takeoff/body/joint_angles.h"

namespace takeoff::track {

void FillPoseFields(const Skeleton& skeleton, const MassModel& masses, const Camera& camera,
                    const Pose& pose, io::FrameRecord* record) {
  const SegmentPoses segments = ForwardKinematics(skeleton, pose);
  const Keypoints keypoints = KeypointsFromSegmentPoses(skeleton, segments);
  io::Keypoints2d k2;
  io::Keypoints3d k3;
  bool all_visible = true;
  for (int i = 0; i < kNumKeypoints; ++i) {
    k3[i] = keypoints[i];
    const auto uv = camera.Project(keypoints[i]);
    all_visible &= uv.has_value();
    k2[i] = uv.value_or(Eigen::Vector2d::Zero());
  }
  record->keypoints_2d.reset();
  if (all_visible) record->keypoints_2d = k2;
  record->keypoints_3d = k3;
  record->com = masses.CenterOfMass(segments);
  record->principal_axis = masses.ComputePrincipalAxes(segments).longitudinal;
  record->joint_angles_deg.clear();
  const ReportedAnglesDeg angles = JointAnglesDegFromKeypoints(keypoints);
  for (int i = 0; i < kNumReportedAngles; ++i) {
    record->joint_angles_deg[std::string(kReportedAngleNames[i])] = angles[i];
  }
}

}  // namespace takeoff::track
