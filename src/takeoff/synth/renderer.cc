#include "takeoff/synth/renderer.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

namespace takeoff::synth {
namespace {

double Uniform(std::mt19937* rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

// Cheap value noise on a lattice, in [0, 1].
float Hash(int x, int y, uint32_t seed) {
  uint32_t h = static_cast<uint32_t>(x) * 374761393u + static_cast<uint32_t>(y) * 668265263u + seed * 2246822519u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return static_cast<float>((h ^ (h >> 16)) & 0xffffff) / static_cast<float>(0xffffff);
}
float ValueNoise(double x, double y, uint32_t seed) {
  const int xi = static_cast<int>(std::floor(x));
  const int yi = static_cast<int>(std::floor(y));
  const float fx = static_cast<float>(x - xi);
  const float fy = static_cast<float>(y - yi);
  const float a = Hash(xi, yi, seed), b = Hash(xi + 1, yi, seed);
  const float c = Hash(xi, yi + 1, seed), d = Hash(xi + 1, yi + 1, seed);
  const float sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  return (a + (b - a) * sx) * (1 - sy) + (c + (d - c) * sx) * sy;
}


Eigen::Vector3f RandomColour(std::mt19937* rng, float lo, float hi) {
  std::uniform_real_distribution<float> u(lo, hi);
  return {u(*rng), u(*rng), u(*rng)};
}

Eigen::Vector3f FloorAlbedo(const Room& room, double x, double y) {
  if (room.tiles) {
    const int ix = static_cast<int>(std::floor(x / room.plank_width));
    const int iy = static_cast<int>(std::floor(y / room.plank_width));
    const Eigen::Vector3f base = ((ix + iy) & 1) ? room.floor_a : room.floor_b;
    return base * (0.92f + 0.08f * ValueNoise(x * 20, y * 20, room.texture_seed));
  }
  const int plank = static_cast<int>(std::floor(x / room.plank_width));
  const float shade = 0.85f + 0.15f * Hash(plank, 7, room.texture_seed);
  const float grain = 0.9f + 0.1f * ValueNoise(x * 40, y * 3, room.texture_seed + plank);
  return room.floor_a * shade * grain;
}

Eigen::Vector3f WallAlbedo(const Room& room, double x, double z) {
  const float blotch = 0.9f + 0.1f * ValueNoise(x * 2, z * 2, room.texture_seed + 99);
  Eigen::Vector3f c = room.wall * blotch;
  if (z < 0.15) c *= 0.6f;  // skirting board
  return c;
}

}  // namespace

Room SampleRoom(std::mt19937* rng, double athlete_y) {
  Room room;
  room.wall_y = athlete_y + Uniform(rng, 1.5, 3.5);
  room.floor_a = RandomColour(rng, 0.2f, 0.7f);
  room.floor_b = (room.floor_a * 0.75f).eval();
  room.wall = RandomColour(rng, 0.35f, 0.9f);
  room.tiles = Uniform(rng, 0, 1) < 0.4;
  room.plank_width = Uniform(rng, 0.12, 0.4);
  const double elevation = DegToRad(Uniform(rng, 35, 75));
  const double azimuth = DegToRad(Uniform(rng, -150, -30));  // light from the camera's side
  room.light_dir = Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                   std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  room.light = static_cast<float>(Uniform(rng, 0.45, 0.85));
  room.ambient = static_cast<float>(Uniform(rng, 0.25, 0.5));
  room.shadow = static_cast<float>(Uniform(rng, 0.5, 0.85));
  room.texture_seed = (*rng)();
  return room;
}

SceneRenderer::SceneRenderer(const Camera& camera, const Room& room, const BodyMesh& mesh,
                             const Skeleton& skeleton, double noise_sigma, uint64_t noise_seed)
    : camera_(camera), room_(room), mesh_(mesh), skeleton_(skeleton),
      width_(camera.intrinsics().image_width), height_(camera.intrinsics().image_height),
      raster_(width_, height_), noise_sigma_(noise_sigma), noise_rng_(noise_seed) {
  BuildBackground();
  shadow_labels_ = cv::Mat(height_, width_, CV_8U);
  noise_ = cv::Mat(height_, width_, CV_32FC3);
  accumulated_ = cv::Mat(height_, width_, CV_32FC3);
  shadowed_ = cv::Mat(height_, width_, CV_32FC3);
}

void SceneRenderer::Render(const std::vector<Pose>& poses, size_t mask_index, cv::Mat* bgr,
                           cv::Mat* mask) {
  accumulated_.setTo(cv::Scalar::all(0));
  for (size_t i = 0; i < poses.size(); ++i) {
    DrawPose(poses[i]);
    accumulated_ += raster_.colour();
    if (i == mask_index) cv::compare(raster_.labels(), 0, *mask, cv::CMP_GT);
  }
  accumulated_ *= 1.0 / static_cast<double>(poses.size());
  noise_rng_.fill(noise_, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(noise_sigma_ / 255.0));
  accumulated_ += noise_;
  accumulated_.convertTo(*bgr, CV_8UC3, 255.0);
}

void SceneRenderer::BuildBackground() {
  background_ = cv::Mat(height_, width_, CV_32FC3);
  floor_ = cv::Mat(height_, width_, CV_8U, cv::Scalar(0));
  direct_ = cv::Mat(height_, width_, CV_32FC3);
  const Eigen::Vector3d centre = camera_.world_from_camera().translation;
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const Eigen::Vector2d n = camera_.NormalizedFromPixel(Eigen::Vector2d(u + 0.5, v + 0.5));
      const Eigen::Vector3d ray = camera_.world_from_camera().rotation * Eigen::Vector3d(n.x(), n.y(), 1.0);
      double t_floor = ray.z() < -1e-9 ? -centre.z() / ray.z() : 1e30;
      double t_wall = ray.y() > 1e-9 ? (room_.wall_y - centre.y()) / ray.y() : 1e30;
      Eigen::Vector3f albedo;
      float diffuse;
      if (t_floor < t_wall) {
        const Eigen::Vector3d p = centre + t_floor * ray;
        albedo = FloorAlbedo(room_, p.x(), p.y());
        diffuse = static_cast<float>(std::max(0.0, room_.light_dir.z()));
        floor_.at<uint8_t>(v, u) = 1;
      } else {
        const Eigen::Vector3d p = centre + std::min(t_wall, 1e3) * ray;
        albedo = WallAlbedo(room_, p.x(), p.z());
        diffuse = static_cast<float>(std::max(0.0, -room_.light_dir.y()));
      }
      const Eigen::Vector3f lit = albedo * (room_.ambient + room_.light * diffuse);
      const Eigen::Vector3f direct = albedo * (room_.light * diffuse * room_.shadow);
      background_.at<cv::Vec3f>(v, u) = cv::Vec3f(lit.x(), lit.y(), lit.z());
      direct_.at<cv::Vec3f>(v, u) = cv::Vec3f(direct.x(), direct.y(), direct.z());
    }
  }
}

void SceneRenderer::DrawPose(const Pose& pose) {
  ForwardKinematics(skeleton_, pose, &segments_);
  mesh_.Pose(segments_, &positions_, &normals_);
  const size_t n = positions_.size();
  screen_.resize(n);
  shadow_uv_.resize(n);
  shadow_ok_.resize(n);
  const Rigid3d& cam_from_world = camera_.cam_from_world();
  const Eigen::Vector3f light = room_.light_dir.cast<float>();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = positions_[i].cast<double>();
    const Eigen::Vector3d in_cam = cam_from_world * p;
    ScreenVertex& s = screen_[i];
    s.depth = static_cast<float>(in_cam.z());
    if (auto uv = camera_.ProjectFromCamera(in_cam)) {
      s.uv = uv->cast<float>();
    } else {
      s.depth = -1;
    }
    const float diffuse = std::max(0.0f, normals_[i].dot(light));
    s.colour = mesh_.albedo()[i] * (room_.ambient + room_.light * diffuse);
    // Shadow: the vertex projected along the light onto the floor.
    const Eigen::Vector3d on_floor = p - (std::max(p.z(), 0.0) / room_.light_dir.z()) * room_.light_dir;
    auto suv = camera_.Project(on_floor);
    shadow_ok_[i] = suv.has_value();
    if (suv) shadow_uv_[i] = suv->cast<float>();
  }
  // The floor under the shadow loses part of its direct light.
  shadow_labels_.setTo(0);
  for (const Eigen::Vector3i& tri : mesh_.triangles()) {
    if (!shadow_ok_[tri[0]] || !shadow_ok_[tri[1]] || !shadow_ok_[tri[2]]) continue;
    raster_.FillLabel(shadow_uv_[tri[0]], shadow_uv_[tri[1]], shadow_uv_[tri[2]], 1, &shadow_labels_);
  }
  cv::bitwise_and(shadow_labels_, floor_, shadow_labels_);
  background_.copyTo(shadowed_);
  cv::subtract(shadowed_, direct_, shadowed_, shadow_labels_);
  raster_.Clear(shadowed_);
  for (const Eigen::Vector3i& tri : mesh_.triangles()) {
    raster_.DrawTriangle(screen_[tri[0]], screen_[tri[1]], screen_[tri[2]], 1);
  }
}

}  // namespace takeoff::synth
