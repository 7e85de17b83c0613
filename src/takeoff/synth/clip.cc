#include "takeoff/synth/clip.h"

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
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
#include "takeoff/track/camera_setup.h"
#include "takeoff/io/video_sink.h"
#include "takeoff/io/bvh.h"
#include "takeoff/synth/body_mesh.h"
#include "takeoff/synth/bvh_motion.h"
#include "takeoff/synth/captured_motion.h"
#include "takeoff/synth/clip_motion.h"
#include "takeoff/synth/renderer.h"
#include "takeoff/synth/skill_motion.h"

namespace takeoff::synth {
namespace {

double Uniform(std::mt19937* rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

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

// Renders every frame of `motion` into out_dir/clip.mp4 (left open in
// `sink`) and the masks; returns the wall time spent rendering. Draws the
// room, outfit and noise from `rng` after the motion's draws.
double RenderClip(const ClipOptions& options, const Camera& camera, const Skeleton& skeleton,
                  const ClipMotion& motion, double distance, std::mt19937* rng,
                  const std::string& out_dir, std::optional<io::VideoSink>* sink) {
  const Room room = SampleRoom(rng, distance);
  const Eigen::Vector3f wall_colour = room.wall;
  const Outfit outfit = SampleOutfit(rng, wall_colour);
  const BodyMesh mesh(skeleton, outfit);
  const double noise_sigma = Uniform(rng, 1.0, 4.0);
  SceneRenderer renderer(camera, room, mesh, skeleton, noise_sigma, (*rng)());

  // Render.
  const int frames = static_cast<int>(std::floor(motion.duration() * options.fps)) + 1;
  io::VideoSinkOptions sink_options;
  sink_options.crf = options.crf;
  sink->emplace(out_dir + "/clip.mp4", options.width, options.height, options.fps, sink_options);
  const std::string mask_dir = out_dir + "/masks";
  std::error_code error;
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
      samples[s] = motion.PoseAt(std::clamp(t + offset, 0.0, motion.duration()));
    }
    renderer.Render(samples, static_cast<size_t>(options.blur_samples / 2), &bgr, &mask);
    render_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    (*sink)->Write(bgr);
    if (options.write_masks) {
      char name[32];
      std::snprintf(name, sizeof(name), "/%04d.png", k);
      cv::imencode(".png", mask, png);
      io::WriteFileAtomically(mask_dir + name, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    }
  }

  return render_seconds;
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

  const int frames = static_cast<int>(std::floor(motion->duration() * options.fps)) + 1;
  double render_seconds = 0;
  std::optional<io::VideoSink> sink;
  if (!options.truth_only) {
    render_seconds = RenderClip(options, camera, skeleton, *motion, distance, &rng, out_dir, &sink);
  }
  // Truth.
  io::AnalysisFile truth;
  truth.format = io::AnalysisFormat::kTruth;
  truth.video = {"clip.mp4", options.fps, options.width, options.height, frames};
  const io::CameraFile camera_file = track::CameraFileOf(intrinsics, camera_pose);
  truth.camera = camera_file;
  truth.athlete = {athlete.stature, athlete.mass, athlete.sex == Sex::kMale ? io::Sex::kMale : io::Sex::kFemale};
  for (int k = 0; k < frames; ++k) {
    truth.frames.push_back(TruthFrame(k, options.fps, *motion, skeleton, masses, camera));
  }
  truth.jumps = motion->TruthJumps(options.fps, frames);

  if (sink) sink->Close();
  io::WriteCameraFile(out_dir + "/camera.json", camera_file);
  io::WriteAnalysisFile(out_dir + "/truth.json", truth);
  ClipSummary summary;
  summary.frames = frames;
  summary.duration_s = frames / options.fps;
  summary.render_seconds = render_seconds;
  summary.message = "wrote " + std::to_string(frames) + (options.truth_only ? " frames of truth to " : " frames to ") + out_dir;
  return summary;
}

}  // namespace takeoff::synth
