#include "takeoff/synth/clip.h"

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "takeoff/body/joint_angles.h"
#include "takeoff/body/mass_model.h"
#include "takeoff/core/error.h"
#include "takeoff/geom/camera.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/io/camera_file.h"
#include "takeoff/io/video_sink.h"
#include "takeoff/io/bvh.h"
#include "takeoff/synth/body_mesh.h"
#include "takeoff/synth/bvh_motion.h"
#include "takeoff/synth/captured_motion.h"
#include "takeoff/synth/clip_motion.h"
#include "takeoff/synth/raster.h"
#include "takeoff/synth/skill_motion.h"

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

// The room and its light, drawn from the seed.
struct Room {
  double wall_y = 8.0;
  Eigen::Vector3f floor_a, floor_b, wall;
  double plank_width = 0.2;
  bool tiles = false;
  Eigen::Vector3d light_dir;  // unit, from the scene towards the light
  float light = 0.7f;
  float ambient = 0.35f;
  float shadow = 0.6f;  // fraction of direct light a shadow removes
  uint32_t texture_seed = 0;
};

Eigen::Vector3f RandomColour(std::mt19937* rng, float lo, float hi) {
  std::uniform_real_distribution<float> u(lo, hi);
  return {u(*rng), u(*rng), u(*rng)};
}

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

// Renders frames of one clip.
class Renderer {
 public:
  Renderer(const Camera& camera, const Room& room, const BodyMesh& mesh, const Skeleton& skeleton,
           uint32_t noise_seed, double noise_sigma)
      : camera_(camera), room_(room), mesh_(mesh), skeleton_(skeleton),
        width_(camera.intrinsics().image_width), height_(camera.intrinsics().image_height),
        raster_(width_, height_), noise_rng_(noise_seed), noise_sigma_(noise_sigma) {
    BuildBackground();
    shadow_labels_ = cv::Mat(height_, width_, CV_8U);
    noise_ = cv::Mat(height_, width_, CV_32FC3);
    accumulated_ = cv::Mat(height_, width_, CV_32FC3);
    shadowed_ = cv::Mat(height_, width_, CV_32FC3);
  }

  // Renders the average of `poses` (sub-frame samples); the mask is the
  // silhouette of poses[mask_index].
  void Render(const std::vector<Pose>& poses, size_t mask_index, cv::Mat* bgr, cv::Mat* mask) {
    accumulated_.setTo(cv::Scalar::all(0));
    for (size_t i = 0; i < poses.size(); ++i) {
      DrawPose(poses[i]);
      accumulated_ += raster_.colour();
      if (i == mask_index) cv::compare(raster_.labels(), 0, *mask, cv::CMP_GT);
    }
    accumulated_ *= 1.0 / static_cast<double>(poses.size());
    cv::randn(noise_, cv::Scalar::all(0), cv::Scalar::all(noise_sigma_ / 255.0));
    accumulated_ += noise_;
    accumulated_.convertTo(*bgr, CV_8UC3, 255.0);
  }

 private:
  void BuildBackground() {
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

  void DrawPose(const Pose& pose) {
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

  const Camera& camera_;
  const Room& room_;
  const BodyMesh& mesh_;
  const Skeleton& skeleton_;
  int width_, height_;
  Raster raster_;
  std::mt19937 noise_rng_;
  double noise_sigma_;
  cv::Mat background_, direct_, floor_, shadow_labels_, shadowed_, noise_, accumulated_;
  SegmentPoses segments_;
  std::vector<Eigen::Vector3f> positions_, normals_;
  std::vector<ScreenVertex> screen_;
  std::vector<Eigen::Vector2f> shadow_uv_;
  std::vector<char> shadow_ok_;
};

io::FrameRecord TruthFrame(int k, double fps, const ClipMotion& motion, const Skeleton& skeleton,
                           const MassModel& masses, const Camera& camera) {
  const double t = k / fps;
  const Pose pose = motion.PoseAt(t);
  const SegmentPoses segments = ForwardKinematics(skeleton, pose);
  const Keypoints keypoints = KeypointsFromSegmentPoses(skeleton, segments);
  io::FrameRecord f;
  f.frame = k;
  f.time_s = t;
  f.status = io::FrameStatus::kTracked;
  f.confidence = 1.0;
  io::Keypoints2d k2;
  io::Keypoints3d k3;
  bool all_visible = true;
  for (int i = 0; i < kNumKeypoints; ++i) {
    k3[i] = keypoints[i];
    const auto uv = camera.Project(keypoints[i]);
    if (!uv) all_visible = false;
    k2[i] = uv.value_or(Eigen::Vector2d::Zero());
  }
  if (all_visible) f.keypoints_2d = k2;
  f.keypoints_3d = k3;
  f.com = masses.CenterOfMass(segments);
  f.principal_axis = masses.ComputePrincipalAxes(segments).longitudinal;
  f.phase = motion.PhaseAt(t);
  const ReportedAnglesDeg angles = JointAnglesDegFromKeypoints(keypoints);
  for (int i = 0; i < kNumReportedAngles; ++i) {
    f.joint_angles_deg[std::string(kReportedAngleNames[i])] = angles[i];
  }
  return f;
}

}  // namespace

void ClipOptions::Check() const {
  CheckOption(width >= 64 && width <= 4096, "width", width, "64 <= width <= 4096");
  CheckOption(height >= 48 && height <= 4096, "height", height, "48 <= height <= 4096");
  CheckOption(fps >= 10 && fps <= 240, "fps", fps, "10 <= fps <= 240");
  CheckOption(blur_samples >= 1 && blur_samples <= 16, "blur_samples", blur_samples,
              "1 <= blur_samples <= 16");
  if (athlete_height_m) {
    CheckOption(*athlete_height_m >= 1.0 && *athlete_height_m <= 2.3, "athlete_height_m",
                *athlete_height_m, "1.0 <= athlete_height_m <= 2.3");
  }
  if (skill == io::Skill::kUnknown && bvh_path.empty()) {
    throw InvalidOptions("skill = unknown; violated constraint skill is a named skill (or a BVH file is given)");
  }
  if (!bvh_path.empty() && athlete_height_m) {
    throw InvalidOptions("athlete_height_m is set with a BVH file; violated constraint: the actor's stature is used");
  }
  CheckOption(bvh_from >= 0, "bvh_from", bvh_from, "bvh_from >= 0");
}

std::optional<View> ParseView(const std::string& name) {
  if (name == "side") return View::kSide;
  if (name == "oblique") return View::kOblique;
  if (name == "front") return View::kFront;
  return std::nullopt;
}

ClipSummary WriteClip(const ClipOptions& options, const std::string& out_dir) {
  options.Check();
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error || !std::filesystem::is_directory(out_dir)) {
    throw InputError("cannot create output folder '" + out_dir + "': " + error.message());
  }
  std::mt19937 rng(options.seed);

  // Athlete.
  Athlete athlete;
  athlete.sex = options.sex ? (*options.sex == io::Sex::kMale ? Sex::kMale : Sex::kFemale)
                            : (Uniform(&rng, 0, 1) < 0.5 ? Sex::kMale : Sex::kFemale);
  std::optional<io::BvhMotion> bvh;
  if (!options.bvh_path.empty()) {
    bvh = io::ReadBvh(options.bvh_path);
    athlete.stature = EstimateStature(*bvh);
    Uniform(&rng, 0, 1);  // keep the seed's draws aligned with authored clips
  } else {
    athlete.stature = options.athlete_height_m.value_or(Uniform(&rng, 1.20, 1.95));
  }
  const double bmi = Uniform(&rng, 17.5, 26.0);
  athlete.mass = bmi * athlete.stature * athlete.stature;
  const BodyDimensions defaults = DefaultDimensions(athlete);
  const Skeleton skeleton(bvh ? BvhDimensions(*bvh, defaults) : defaults);
  const MassModel masses(athlete, skeleton);

  // Camera.
  CameraIntrinsics intrinsics;
  intrinsics.image_width = options.width;
  intrinsics.image_height = options.height;
  const double hfov = DegToRad(Uniform(&rng, 50, 70));
  intrinsics.fx = intrinsics.fy = 0.5 * options.width / std::tan(0.5 * hfov);
  intrinsics.cx = 0.5 * options.width + Uniform(&rng, -0.01, 0.01) * options.width;
  intrinsics.cy = 0.5 * options.height + Uniform(&rng, -0.01, 0.01) * options.height;
  CameraPose camera_pose;
  camera_pose.height = Uniform(&rng, 0.8, 1.6);
  camera_pose.pitch = DegToRad(Uniform(&rng, -10, -1));
  camera_pose.roll = DegToRad(Uniform(&rng, -2, 2));
  const Camera camera(intrinsics, camera_pose);

  // Motion, placed so the whole jump stays in view.
  const double direction = Uniform(&rng, 0, 1) < 0.5 ? 1.0 : -1.0;
  double yaw = 0;  // heading of the athlete's facing (or travel) about world z
  switch (options.view) {
    case View::kSide: yaw = -direction * M_PI / 2; break;
    case View::kOblique: yaw = -direction * (M_PI / 2 - DegToRad(Uniform(&rng, 20, 45))); break;
    case View::kFront: yaw = M_PI; break;
  }
  const double vfov = 2 * std::atan(0.5 * options.height / intrinsics.fy);
  auto distance_for = [&](const Eigen::Vector2d& travel, double height_needed) {
    const double needed_across = std::abs(travel.x()) + 2 * 0.45 * athlete.stature;
    return std::max({3.0, (height_needed / 2) / std::tan(vfov / 2) + 0.5,
                     (needed_across / 2) / std::tan(hfov / 2) + std::abs(travel.y()) / 2}) *
           Uniform(&rng, 1.0, 1.2);
  };
  std::unique_ptr<ClipMotion> motion;
  double distance = 0;
  if (bvh) {
    // Heading of the take: its travel, or where the pelvis faces if it stays put.
    const Keypoints first = BvhKeypoints(*bvh, std::min(options.bvh_from, bvh->num_frames - 1));
    const int last_frame = options.bvh_to < 0 ? bvh->num_frames - 1 : std::min(options.bvh_to, bvh->num_frames - 1);
    const Keypoints last = BvhKeypoints(*bvh, last_frame);
    Eigen::Vector2d heading = (last[0] - first[0]).head<2>();
    if (heading.norm() < 0.3) {
      const Eigen::Vector3d right = first[static_cast<int>(Keypoint::kRightHip)] - first[static_cast<int>(Keypoint::kLeftHip)];
      heading = Eigen::Vector3d::UnitZ().cross(right).head<2>();
    }
    BvhRetargetOptions retarget;
    retarget.from_frame = options.bvh_from;
    retarget.to_frame = options.bvh_to;
    // Turn the take so that its heading points like an authored athlete's facing (+y turned by yaw).
    retarget.yaw = (yaw + M_PI / 2) - std::atan2(heading.y(), heading.x());
    RetargetedMotion retargeted = RetargetBvh(*bvh, skeleton, retarget);
    Eigen::Vector2d travel = (retargeted.poses.back().root_position - retargeted.poses.front().root_position).head<2>();
    double top = 0;
    for (const Pose& pose : retargeted.poses) top = std::max(top, pose.root_position.z());
    distance = distance_for(travel, top + 0.5 * athlete.stature + 0.8);
    motion = std::make_unique<CapturedMotion>(std::move(retargeted), skeleton, masses,
                                              Eigen::Vector2d(0, distance), options.skill);
  } else {
    SkillParameters parameters = SampleSkillParameters(options.skill, &rng);
    parameters.facing += yaw;
    parameters.start_xy = Eigen::Vector2d(0, 5);
    const SkillMotion draft(parameters, skeleton, masses);
    const Eigen::Vector2d travel = draft.PoseAt(draft.duration()).root_position.head<2>() -
                                   draft.PoseAt(0).root_position.head<2>();
    distance = distance_for(travel, athlete.stature * 1.6 + 0.4);
    parameters.start_xy = Eigen::Vector2d(0, distance) - 0.5 * travel;
    motion = std::make_unique<AuthoredMotion>(parameters, skeleton, masses);
  }

  const Room room = SampleRoom(&rng, distance);
  const Eigen::Vector3f wall_colour = room.wall;
  const Outfit outfit = SampleOutfit(&rng, wall_colour);
  const BodyMesh mesh(skeleton, outfit);
  const double noise_sigma = Uniform(&rng, 1.0, 4.0);
  Renderer renderer(camera, room, mesh, skeleton, rng(), noise_sigma);

  // Render.
  const int frames = static_cast<int>(std::floor(motion->duration() * options.fps)) + 1;
  io::VideoSinkOptions sink_options;
  sink_options.crf = options.crf;
  io::VideoSink sink(out_dir + "/clip.mp4", options.width, options.height, options.fps, sink_options);
  const std::string mask_dir = out_dir + "/masks";
  if (options.write_masks) std::filesystem::create_directories(mask_dir, error);
  std::vector<Pose> samples(options.blur_samples);
  const double shutter_s = 0.5 / options.fps;
  cv::Mat bgr, mask;
  double render_seconds = 0;
  std::vector<uchar> png;
  for (int k = 0; k < frames; ++k) {
    const auto start = std::chrono::steady_clock::now();
    const double t = k / options.fps;
    for (int s = 0; s < options.blur_samples; ++s) {
      const double offset = options.blur_samples == 1 ? 0.0
          : shutter_s * (static_cast<double>(s) / (options.blur_samples - 1) - 0.5);
      samples[s] = motion->PoseAt(std::clamp(t + offset, 0.0, motion->duration()));
    }
    renderer.Render(samples, static_cast<size_t>(options.blur_samples / 2), &bgr, &mask);
    render_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    sink.Write(bgr);
    if (options.write_masks) {
      char name[32];
      std::snprintf(name, sizeof(name), "/%04d.png", k);
      cv::imencode(".png", mask, png);
      io::WriteFileAtomically(mask_dir + name, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    }
  }

  // Truth.
  io::AnalysisFile truth;
  truth.format = io::AnalysisFormat::kTruth;
  truth.video = {"clip.mp4", options.fps, options.width, options.height, frames};
  io::CameraFile camera_file;
  camera_file.image_width = options.width;
  camera_file.image_height = options.height;
  camera_file.fx = intrinsics.fx;
  camera_file.fy = intrinsics.fy;
  camera_file.cx = intrinsics.cx;
  camera_file.cy = intrinsics.cy;
  camera_file.distortion = intrinsics.distortion;
  camera_file.pose = io::CameraPose{camera_pose.height, RadToDeg(camera_pose.pitch), RadToDeg(camera_pose.roll)};
  truth.camera = camera_file;
  truth.athlete = {athlete.stature, athlete.mass, athlete.sex == Sex::kMale ? io::Sex::kMale : io::Sex::kFemale};
  for (int k = 0; k < frames; ++k) {
    truth.frames.push_back(TruthFrame(k, options.fps, *motion, skeleton, masses, camera));
  }
  truth.jumps = motion->TruthJumps(options.fps, frames);

  sink.Close();
  io::WriteCameraFile(out_dir + "/camera.json", camera_file);
  io::WriteAnalysisFile(out_dir + "/truth.json", truth);
  ClipSummary summary;
  summary.frames = frames;
  summary.duration_s = frames / options.fps;
  summary.render_seconds = render_seconds;
  summary.message = "wrote " + std::to_string(frames) + " frames to " + out_dir;
  return summary;
}

}  // namespace takeoff::synth
