#pragma once

// The world the tracker's tests run in: the default female athlete's body
// model, seen through TestCamera(), scored with the default options, and
// evidence drawn from the model itself (its projected capsules as the
// silhouette).

#include <opencv2/core.hpp>

#include "takeoff/body/anthropometry.h"
#include "takeoff/track/pose_scorer.h"
#include "takeoff/vision/evidence.h"
#include "tests/track/test_camera.h"

namespace takeoff::track::test_support {

inline constexpr int kWidth = 320;   // TestCamera()'s image
inline constexpr int kHeight = 240;

struct World {
  Skeleton skeleton{DefaultDimensions(Athlete::Default(Sex::kFemale))};
  BodySolids solids = MakeBodySolids(skeleton, DefaultSegmentShapes(skeleton));
  Camera camera = TestCamera();
  PoseScorer scorer{skeleton, solids, camera, ScoringOptions()};
};

// Evidence whose silhouette is the union of the projected capsules of `pose`
// (nobody when null).
inline void DrawEvidence(const World& world, const Pose* pose, vision::Evidence* evidence) {
  cv::Mat mask = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  if (pose) {
    SegmentPoses segments;
    ForwardKinematics(world.skeleton, *pose, &segments);
    ImageCapsules capsules;
    ProjectSolids(world.camera, world.solids, segments, &capsules);
    DrawCapsules(capsules, &mask);
  }
  vision::ReplaceSilhouette(mask, evidence);
}

}  // namespace takeoff::track::test_support
