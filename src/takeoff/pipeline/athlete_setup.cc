#include "takeoff/pipeline/athlete_setup.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "takeoff/track/camera_setup.h"
#include "takeoff/track/initialise.h"

namespace takeoff::pipeline {

namespace {

// The image row of a joint the detector is sure of, if any.
std::optional<float> SureRow(const track::KeypointEvidence& keypoints, track::CueJoint joint) {
  constexpr float kMinScore = 0.3f;
  const int j = static_cast<int>(joint);
  if (keypoints.count[j] == 0 || keypoints.candidates[j][0].score < kMinScore) return std::nullopt;
  return keypoints.candidates[j][0].pixel.y();
}

// The mean row of the sure ones of a left/right pair.
std::optional<float> PairRow(const track::KeypointEvidence& keypoints, track::CueJoint left, track::CueJoint right) {
  const auto l = SureRow(keypoints, left);
  const auto r = SureRow(keypoints, right);
  if (l && r) return 0.5f * (*l + *r);
  return l ? l : r;
}

}  // namespace

cv::Rect WholeBodyBox(const cv::Rect& box, const track::KeypointEvidence* keypoints) {
  using track::CueJoint;
  if (keypoints == nullptr) return box;
  const auto nose = SureRow(*keypoints, CueJoint::kNose);
  const auto shoulders = PairRow(*keypoints, CueJoint::kLeftShoulder, CueJoint::kRightShoulder);
  const auto hips = PairRow(*keypoints, CueJoint::kLeftHip, CueJoint::kRightHip);
  const auto ankles = PairRow(*keypoints, CueJoint::kLeftAnkle, CueJoint::kRightAnkle);
  if (!nose || !shoulders || !hips || !ankles) return box;
  if (!(*nose < *shoulders && *shoulders < *hips && *hips < *ankles)) return box;
  // Standing: the head is about 0.13 of the stature, the nose tip two thirds
  // of the way from the vertex to the chin (0.087); the ankle joint is 0.039
  // of it above the sole (de Leva's foot, body/anthropometry.h). So nose to
  // ankle is 0.874 of the stature.
  const double extent = *ankles - *nose;
  const int top = static_cast<int>(std::floor(*nose - (0.087 / 0.874) * extent));
  const int bottom = static_cast<int>(std::ceil(*ankles + (0.039 / 0.874) * extent));
  // Those ratios vary from body to body by a few per cent of the extent,
  // while a whole silhouette is exact to a pixel: the box grows only where it
  // clearly misses a part (by more than 8 % of the extent).
  const double slack = 0.08 * extent;
  const int y0 = box.y - top > slack ? top : box.y;
  const int y1 = bottom - (box.y + box.height) > slack ? bottom : box.y + box.height;
  return cv::Rect(box.x, y0, box.width, y1 - y0);
}

std::optional<AthleteSetup> AthleteSetupFrom(const vision::Evidence& evidence, const AthleteSetupInput& input,
                                             const track::KeypointEvidence* keypoints) {
  const vision::FrameStatus& status = evidence.status;
  if (status.no_person || status.cut_by_border || status.athlete_box.height < input.min_height_px ||
      !track::DetectorAllowsUprightStart(keypoints)) {
    return std::nullopt;
  }
  AthleteSetup setup;
  setup.athlete = Athlete::Default(input.sex);
  if (input.mass_kg) setup.athlete.mass = *input.mass_kg;
  const CameraIntrinsics intrinsics = input.camera ? track::IntrinsicsOf(*input.camera)
                                                   : track::DefaultIntrinsics(input.image.width, input.image.height);
  if (input.camera && input.camera->pose) {
    setup.camera = Camera(intrinsics, track::PoseOf(*input.camera));
    if (input.stature_m) {
      setup.athlete.stature = *input.stature_m;
    } else if (const auto measured = track::StatureFromBox(setup.camera, WholeBodyBox(status.athlete_box, keypoints))) {
      // The silhouette reaches a little past the vertex and the soles; clamp to adults and children.
      setup.athlete.stature = std::clamp(*measured, 1.0, 2.2);
      setup.stature_measured = true;
    }
  } else {
    if (input.stature_m) setup.athlete.stature = *input.stature_m;
    const auto pose = track::CameraPoseFromBox(intrinsics, status.athlete_box, setup.athlete.stature);
    if (!pose) return std::nullopt;
    setup.camera = Camera(intrinsics, *pose);
    setup.camera_estimated = true;
  }
  if (!input.mass_kg) {
    const Athlete reference = Athlete::Default(input.sex);
    setup.athlete.mass = reference.mass * std::pow(setup.athlete.stature / reference.stature, 2);
  }
  setup.camera_file = track::CameraFileOf(setup.camera.intrinsics(),
                                          CameraPoseFromWorldFromCamera(setup.camera.world_from_camera()));
  return setup;
}

}  // namespace takeoff::pipeline
