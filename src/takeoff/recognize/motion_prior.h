#pragma once

// The recognizer's feedback to the tracker (the paper's CHMR): for the
// recognised phase and skill, the joint-angle velocities the training data
// showed, and which degrees of freedom move. A tracker may use it to shape
// its particle diffusion (spread where the DOF moves, little where it does
// not). Whether that helps tracking is for the tracker to measure.

#include <string>
#include <string_view>
#include <vector>

#include "takeoff/biomech/phases.h"
#include "takeoff/recognize/model.h"

namespace takeoff::recognize {

// Expected motion of the reported joint angles (body/joint_angles.h,
// kReportedAngleNames order) during one phase of one skill.
struct MotionPrior {
  bool found = false;                 // false: the model has no statistics for this phase
  bool skill_specific = false;        // the figures are the skill's own (else every skill's)
  std::vector<std::string_view> dof;  // angle names
  std::vector<double> mean_rad_s;     // mean velocity, rad/s
  std::vector<double> std_rad_s;      // standard deviation of the velocity, rad/s
  std::vector<bool> moving;           // |mean| or std above `moving_rad_s`
  int training_frames = 0;
};

// The prior for (phase, skill); `skill` is a formats.md name, or empty for
// any skill. Falls back to all skills together when the skill has no
// statistics for that phase. A DOF counts as moving when its mean speed or
// its spread exceeds `moving_rad_s`.
MotionPrior MotionPriorFor(const RecognizerModel& model, Phase phase, std::string_view skill,
                           double moving_rad_s = 1.0);

}  // namespace takeoff::recognize
