#pragma once

// Where to crop the next frame, as MoveNet's authors describe it (the
// TensorFlow Hub MoveNet tutorial's "cropping algorithm"): start from the
// whole frame, then centre each frame's square on the previous frame's hips,
// with a half side of the larger of 1.9 times the torso's extent and 1.2
// times the body's extent (joints scoring above 0.2), never larger than
// needed to reach the frame's farthest edge; when the torso is not seen, or
// that square would exceed the whole frame, go back to the whole frame.
//
// This is the "detector alone" crop. The tracker drives the crop from its
// own predicted pose instead (so it stays right through a salto, when the
// detector's own keypoints fail).

#include <opencv2/core.hpp>

#include "takeoff/cue/keypoint_detector.h"

namespace takeoff::cue {

// The constants of the authors' cropping.
struct FollowingCropOptions {
  float min_score = 0.2f;     // a keypoint counts as seen above this score, 0..1
  double torso_factor = 1.9;  // half side >= this times the torso's extent from the hips, > 0
  double body_factor = 1.2;   // half side >= this times the seen body's extent, > 0
  void Check() const;         // throws InvalidOptions naming the field
};

// The whole frame: a square of side max(width, height) on the frame's centre
// (the parts outside the frame are black in the crop).
SquareCrop WholeFrameCrop(cv::Size frame);

// The crop for the next frame from `previous`'s keypoints (image pixels).
SquareCrop FollowingCrop(const Detection& previous, cv::Size frame,
                         const FollowingCropOptions& options = {});

}  // namespace takeoff::cue
