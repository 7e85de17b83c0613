#pragma once

// The athlete and the camera, fixed once a whole upright silhouette is seen:
// the one rule `takeoff analyze` and `takeoff live` share. The camera comes
// from camera.json, or is estimated from the silhouette's box (a level
// camera, the default field of view when there is no camera.json); the
// stature is the given one, or measured on the box when the camera pose is
// known (the box grown to the head and feet a keypoint detector sees, when
// the silhouette misses them: a still head learned into the background); the mass is the given one, or the sex's default scaled with the
// stature squared (a constant body-mass index).

#include <optional>

#include <opencv2/core.hpp>

#include "takeoff/body/anthropometry.h"
#include "takeoff/geom/camera.h"
#include "takeoff/io/camera_file.h"
#include "takeoff/track/keypoint_evidence.h"
#include "takeoff/vision/evidence.h"

namespace takeoff::pipeline {

// What the athlete setup is given besides the frame.
struct AthleteSetupInput {
  std::optional<io::CameraFile> camera;  // camera.json; its pose may be absent
  std::optional<double> stature_m;       // unset: measured or default
  std::optional<double> mass_kg;         // unset: default for the sex, scaled by stature
  Sex sex = Sex::kFemale;
  int min_height_px = 20;                // a smaller silhouette is no athlete
  cv::Size image;                        // the video's size
};

struct AthleteSetup {
  Athlete athlete;
  Camera camera;
  io::CameraFile camera_file;
  bool camera_estimated = false;
  bool stature_measured = false;
};

// The setup from `evidence`, or nullopt when its silhouette is not a whole
// upright athlete (none, cut by the border, too small, a body the detector
// does not see upright: track::DetectorAllowsUprightStart, or a box no
// camera fits). `keypoints`, when given, is a detector's view of the same frame.
std::optional<AthleteSetup> AthleteSetupFrom(const vision::Evidence& evidence, const AthleteSetupInput& input,
                                             const track::KeypointEvidence* keypoints = nullptr);

// The athlete's box grown to what an upright body's detected keypoints say
// it spans: the vertex above the nose and the soles below the ankles, at
// an adult's proportions (the vertex 10 % and the soles 4.5 % of the
// nose-to-ankle height beyond them), where the box falls short of that by
// more than 8 % of the height (a whole silhouette is the better measure; the
// ratios vary from body to body). `box` when the detector is unsure of the nose or
// both ankles, or the body is not upright (nose, shoulders, hips, ankles
// not in that order from the top). Never smaller than `box`.
cv::Rect WholeBodyBox(const cv::Rect& box, const track::KeypointEvidence* keypoints);

}  // namespace takeoff::pipeline
