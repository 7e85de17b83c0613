#include "takeoff/cue/crop.h"

#include <algorithm>
#include <cmath>

#include "takeoff/core/error.h"

namespace takeoff::cue {
namespace {

const DetectedKeypoint& Get(const Detection& d, CocoKeypoint k) {
  return d.keypoints[static_cast<int>(k)];
}

}  // namespace

void FollowingCropOptions::Check() const {
  CheckOption(min_score >= 0.0f && min_score <= 1.0f, "min_score", min_score,
              "0 <= min_score <= 1");
  CheckOption(torso_factor > 0, "torso_factor", torso_factor, "torso_factor > 0");
  CheckOption(body_factor > 0, "body_factor", body_factor, "body_factor > 0");
}

SquareCrop WholeFrameCrop(cv::Size frame) {
  return {0.5 * frame.width, 0.5 * frame.height,
          static_cast<double>(std::max(frame.width, frame.height))};
}

SquareCrop FollowingCrop(const Detection& previous, cv::Size frame,
                         const FollowingCropOptions& options) {
  options.Check();
  const auto seen = [&](CocoKeypoint k) { return Get(previous, k).score > options.min_score; };
  const bool torso_seen = (seen(CocoKeypoint::kLeftHip) || seen(CocoKeypoint::kRightHip)) &&
                          (seen(CocoKeypoint::kLeftShoulder) || seen(CocoKeypoint::kRightShoulder));
  if (!torso_seen) return WholeFrameCrop(frame);

  const double centre_x =
      0.5 * (Get(previous, CocoKeypoint::kLeftHip).x + Get(previous, CocoKeypoint::kRightHip).x);
  const double centre_y =
      0.5 * (Get(previous, CocoKeypoint::kLeftHip).y + Get(previous, CocoKeypoint::kRightHip).y);
  double torso = 0;
  for (CocoKeypoint k : {CocoKeypoint::kLeftShoulder, CocoKeypoint::kRightShoulder,
                         CocoKeypoint::kLeftHip, CocoKeypoint::kRightHip}) {
    torso = std::max(
        {torso, std::abs(centre_x - Get(previous, k).x), std::abs(centre_y - Get(previous, k).y)});
  }
  double body = 0;
  for (const DetectedKeypoint& k : previous.keypoints) {
    if (k.score <= options.min_score) continue;
    body = std::max({body, std::abs(centre_x - k.x), std::abs(centre_y - k.y)});
  }
  double half = std::max(options.torso_factor * torso, options.body_factor * body);
  half = std::min(half,
                  std::max({centre_x, frame.width - centre_x, centre_y, frame.height - centre_y}));
  if (!(half > 0) || half > 0.5 * std::max(frame.width, frame.height)) {
    return WholeFrameCrop(frame);
  }
  return {centre_x, centre_y, 2 * half};
}

}  // namespace takeoff::cue
