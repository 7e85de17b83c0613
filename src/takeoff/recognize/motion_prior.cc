#include "takeoff/recognize/motion_prior.h"

#include <cmath>

#include "takeoff/body/joint_angles.h"

namespace takeoff::recognize {

MotionPrior MotionPriorFor(const RecognizerModel& model, Phase phase, std::string_view skill,
                           double moving_rad_s) {
  const int chain = skill.empty() ? kSharedState : model.ChainIndex(skill);
  const PhaseMotionStats* specific = nullptr;
  const PhaseMotionStats* shared = nullptr;
  for (const PhaseMotionStats& s : model.motion_stats) {
    if (s.phase != phase || s.frames == 0) continue;
    if (s.chain == kSharedState) shared = &s;
    if (chain >= 0 && s.chain == chain) specific = &s;
  }
  MotionPrior prior;
  const PhaseMotionStats* use = specific ? specific : shared;
  if (!use || use->mean_rad_s.size() != static_cast<size_t>(kNumReportedAngles)) return prior;
  prior.found = true;
  prior.skill_specific = specific != nullptr;
  prior.training_frames = use->frames;
  prior.mean_rad_s = use->mean_rad_s;
  prior.std_rad_s = use->std_rad_s;
  for (int k = 0; k < kNumReportedAngles; ++k) {
    prior.dof.push_back(kReportedAngleNames[k]);
    prior.moving.push_back(std::abs(use->mean_rad_s[k]) > moving_rad_s ||
                           use->std_rad_s[k] > moving_rad_s);
  }
  return prior;
}

}  // namespace takeoff::recognize
