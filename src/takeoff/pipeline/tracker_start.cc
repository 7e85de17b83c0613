#include "takeoff/pipeline/tracker_start.h"

#include <filesystem>

#include "takeoff/body/anthropometry.h"
#include "takeoff/core/check.h"
#include "takeoff/track/body_outline.h"
#include "takeoff/track/frame_record.h"
#include "takeoff/track/initialise.h"

namespace takeoff::pipeline {

io::FrameRecord StartedTracker::Record(const track::TrackedFrame& tracked, double fps) const {
  io::FrameRecord r;
  r.frame = tracked.frame;
  r.time_s = tracked.frame / fps;
  r.status = tracked.status;
  r.confidence = tracked.confidence;
  if (tracked.pose) {
    TAKEOFF_DCHECK(skeleton && masses);
    track::FillPoseFields(*skeleton, *masses, camera, *tracked.pose, &r);
  }
  return r;
}

StartedTracker StartTracker(const AthleteSetup& setup, const vision::Evidence& evidence, double fps,
                            const track::TrackerOptions& options) {
  StartedTracker started;
  started.camera = setup.camera;
  started.skeleton = std::make_unique<Skeleton>(DefaultDimensions(setup.athlete));
  started.masses = std::make_unique<MassModel>(setup.athlete, *started.skeleton);
  track::BodySolids solids =
      track::MakeBodySolids(*started.skeleton, DefaultSegmentShapes(*started.skeleton));
  track::FrameTarget target;
  target.Prepare(evidence, options.scoring.cover_samples);
  started.radius_scale = track::FitRadiusScale(*started.skeleton, solids, setup.camera,
                                               options.scoring, target, evidence.status.athlete_box,
                                               {0.9, 1.0, 1.1, 1.2, 1.35}, 4, options.start_fit);
  track::ScaleRadii(started.radius_scale, &solids);
  started.scorer =
      std::make_unique<track::PoseScorer>(*started.skeleton, solids, setup.camera, options.scoring);
  started.tracker = std::make_unique<track::Tracker>(*started.scorer, fps, options);
  return started;
}

io::AnalysisFile PosesFileHeader(const std::string& video, double fps, int width, int height,
                                 int64_t frames, const AthleteSetup& setup) {
  io::AnalysisFile poses;
  poses.video.path = std::filesystem::path(video).filename().string();
  poses.video.fps = fps;
  poses.video.width = width;
  poses.video.height = height;
  poses.video.frames = frames;
  poses.camera = setup.camera_file;
  poses.athlete.height_m = setup.athlete.stature;
  poses.athlete.mass_kg = setup.athlete.mass;
  poses.athlete.sex = setup.athlete.sex == Sex::kMale ? io::Sex::kMale : io::Sex::kFemale;
  return poses;
}

}  // namespace takeoff::pipeline
