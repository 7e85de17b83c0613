#pragma once

// The clone body's texture as the tracker's region term (the paper's
// Equation 3) uses it: the colour of each segment in a few rings along its
// spine, learned from the frames the tracker fits well, with the number of
// observations behind each ring as its accuracy. A ring no frame has shown
// yet has no accuracy, and the region term ignores it. Fixed-size: learning
// and reading allocate nothing.

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Core>

#include "takeoff/body/skeleton.h"

namespace takeoff::track {

// Rings along each segment's spine.
inline constexpr int kAppearanceRings = 4;

// A pixel's colour as the region term compares it: chroma as the point
// (s cos h, s sin h) of the hue circle (no wrap-around at red), and half the
// intensity (shading on a moving body changes the brightness far more than
// the hue).
inline Eigen::Vector3f RegionColour(float hue, float saturation, float intensity) {
  return Eigen::Vector3f(saturation * std::cos(hue), saturation * std::sin(hue), 0.5f * intensity);
}

class BodyAppearance {
 public:
  // Forgets every colour.
  void Clear() {
    for (auto& ring : mean_) ring.setZero();
    observations_.fill(0);
  }
  // Adds one observation of `colour` on `ring` of `segment`: a running mean
  // over the last `memory` observations or so (clothing does not change, the
  // light on it slowly does).
  void Observe(Segment segment, int ring, const Eigen::Vector3f& colour, float memory) {
    const int i = Index(segment, ring);
    observations_[i] += 1;
    mean_[i] += (colour - mean_[i]) / std::min(observations_[i], memory);
  }
  const Eigen::Vector3f& colour(Segment segment, int ring) const { return mean_[Index(segment, ring)]; }
  float observations(Segment segment, int ring) const { return observations_[Index(segment, ring)]; }

 private:
  static int Index(Segment segment, int ring) { return static_cast<int>(segment) * kAppearanceRings + ring; }
  std::array<Eigen::Vector3f, kNumSegments * kAppearanceRings> mean_{};
  std::array<float, kNumSegments * kAppearanceRings> observations_{};
};

}  // namespace takeoff::track
