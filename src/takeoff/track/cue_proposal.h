#pragma once

// Proposals from the learned keypoint detector: a limb moved to where the
// detector sees it. The particle filter's process model moves a limb a few
// hundredths of a radian per frame; a split leap's front leg or a kick swings
// ten times as far, and once the model's limb lies on the other limb, the
// clamped image terms no longer pull it out. The detector still sees it, so
// some particles are proposed with their limbs re-aimed at the detection
// (importance sampling, Isard and Blake's ICondensation); the observation
// model then weighs them like any other particle, so a wrong detection is
// just a particle that scores badly.
//
// A limb (hip-knee-ankle, shoulder-elbow-wrist) is re-aimed by Gauss-Newton
// on its four DOFs (three at the proximal joint, the middle joint's flexion):
// the projected middle and end joints onto the detector's strongest
// candidates, with a weak pull to the starting angles so that of the two
// depths a joint may take on its viewing ray, the one nearer the start wins.
// Which detected side a limb goes to is decided per pair by proximity to the
// pose's own limbs, so a proposal keeps the sides the motion had. Fixed-size
// throughout: no allocation.

#include "takeoff/body/kinematics.h"
#include "takeoff/geom/camera.h"
#include "takeoff/track/keypoint_evidence.h"

namespace takeoff::track {

struct CueProposalOptions {
  float min_score = 0.3f;        // detections below this are not aimed at, [0, 1]
  double angle_sigma_rad = 0.6;  // pull to the starting angles, > 0
  int iterations = 4;            // Gauss-Newton steps per limb, >= 1
  double min_miss_px = 12;       // a limb is re-aimed only when a joint misses its detection
                                 // by more (a lost limb, not a near one), pixels, >= 0
  void Check() const;            // throws InvalidOptions naming the field
};

// Re-aims each limb of `pose` whose middle or end joint the detector saw
// with at least options.min_score and that misses it by more than
// options.min_miss_px. Returns the number of limbs moved.
int AimLimbsAtCue(const Skeleton& skeleton, const Camera& camera, const KeypointEvidence& keypoints,
                  const CueProposalOptions& options, Pose* pose);

}  // namespace takeoff::track
