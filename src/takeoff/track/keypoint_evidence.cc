#include "takeoff/track/keypoint_evidence.h"

namespace takeoff::track {

void KeypointEvidence::Add(CueJoint joint, const Eigen::Vector2f& pixel, float score) {
  const int j = static_cast<int>(joint);
  auto& list = candidates[j];
  int& n = count[j];
  int at = n;
  while (at > 0 && list[at - 1].score < score) --at;
  if (at >= kMaxCueCandidates) return;
  for (int k = std::min(n, kMaxCueCandidates - 1); k > at; --k) list[k] = list[k - 1];
  list[at] = {pixel, score};
  if (n < kMaxCueCandidates) ++n;
}

}  // namespace takeoff::track
