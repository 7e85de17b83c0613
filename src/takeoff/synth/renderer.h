#pragma once

// The synthetic clips' renderer: a room (textured floor and back wall) lit
// by a directional light with a cast shadow on the floor, the skinned body
// mesh shaded by the same light, motion blur by averaging sub-frame
// renders, and Gaussian sensor noise. Not thread-safe; buffers are
// allocated once per renderer.

#include <random>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "takeoff/body/kinematics.h"
#include "takeoff/geom/camera.h"
#include "takeoff/synth/body_mesh.h"
#include "takeoff/synth/raster.h"

namespace takeoff::synth {

// The room and its light, drawn from the seed.
struct Room {
  double wall_y = 8.0;                // back wall plane y = wall_y, metres
  Eigen::Vector3f floor_a{0.5f, 0.4f, 0.3f}, floor_b{0.4f, 0.3f, 0.2f}, wall{0.7f, 0.7f, 0.7f};
  double plank_width = 0.2;           // metres (planks or tiles)
  bool tiles = false;
  Eigen::Vector3d light_dir{0.3, -0.5, 0.8};  // unit, from the scene towards the light
  float light = 0.7f;                 // direct light strength
  float ambient = 0.35f;
  float shadow = 0.6f;                // fraction of direct light a shadow removes
  uint32_t texture_seed = 0;
};

// A room behind an athlete standing at world y = athlete_y.
Room SampleRoom(std::mt19937* rng, double athlete_y);

// Renders frames of one clip.
class SceneRenderer {
 public:
  // Does not take ownership; all must outlive the renderer.
  SceneRenderer(const Camera& camera, const Room& room, const BodyMesh& mesh,
                const Skeleton& skeleton, double noise_sigma, uint64_t noise_seed);
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Renders the average of `poses` (sub-frame samples) into `bgr` (CV_8UC3)
  // and the silhouette of poses[mask_index] into `mask` (CV_8U, 0/255).
  void Render(const std::vector<Pose>& poses, size_t mask_index, cv::Mat* bgr, cv::Mat* mask);

 private:
  void BuildBackground();
  void DrawPose(const Pose& pose);

  const Camera& camera_;
  const Room& room_;
  const BodyMesh& mesh_;
  const Skeleton& skeleton_;
  int width_, height_;
  Raster raster_;
  double noise_sigma_;
  cv::RNG noise_rng_;  // seeded: the same seed gives the same noise
  cv::Mat background_, direct_, floor_, shadow_labels_, shadowed_, noise_, accumulated_;
  SegmentPoses segments_;
  std::vector<Eigen::Vector3f> positions_, normals_;
  std::vector<ScreenVertex> screen_;
  std::vector<Eigen::Vector2f> shadow_uv_;
  std::vector<char> shadow_ok_;
};

}  // namespace takeoff::synth
