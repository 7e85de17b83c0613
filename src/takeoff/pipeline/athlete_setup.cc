#include "takeoff/pipeline/athlete_setup.h"

#include <algorithm>
#include <cmath>

#include "takeoff/track/camera_setup.h"
#include "takeoff/track/initialise.h"

namespace takeoff::pipeline {

std::optional<AthleteSetup> AthleteSetupFrom(const vision::Evidence& evidence, const AthleteSetupInput& input) {
  const vision::FrameStatus& status = evidence.status;
  if (status.no_person || status.cut_by_border || status.athlete_box.height < input.min_height_px) {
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
    } else if (const auto measured = track::StatureFromBox(setup.camera, status.athlete_box)) {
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
