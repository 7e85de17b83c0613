#pragma once

// A small analysis with exact, simple physics for the report tests: a
// rigid-segment stick figure (constant bone lengths) standing, taking off,
// tucking through a ballistic flight with a part somersault, and landing;
// some frames may be marked lost or unsure. And a test video of matching size.

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>

#include "takeoff/body/joint_angles.h"
#include "takeoff/geom/camera.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/io/video_sink.h"

namespace takeoff::testing {

inline constexpr double kGravity = 9.81;

struct SyntheticAnalysisSpec {
  int num_frames = 60;
  double fps = 30.0;
  int takeoff_frame = 20;
  int landing_frame = 40;
  double somersault_deg = 60.0;  // rotation over the flight
  std::set<int> lost_frames;     // status "lost", null pose
  std::set<int> unsure_frames;   // tracked with confidence 0.3
  int video_width = 320;
  int video_height = 240;
};

inline io::CameraFile SyntheticCamera(const SyntheticAnalysisSpec& spec) {
  io::CameraFile camera;
  camera.image_width = spec.video_width;
  camera.image_height = spec.video_height;
  camera.fx = camera.fy = 0.866 * spec.video_width;
  camera.cx = spec.video_width / 2.0;
  camera.cy = spec.video_height / 2.0;
  camera.pose = io::CameraPose{1.1, -4.0, 0.0};
  return camera;
}

// Pelvis height while standing, metres.
inline constexpr double kStandingPelvisM = 0.95;

inline io::AnalysisFile SyntheticAnalysis(const SyntheticAnalysisSpec& spec = {}) {
  using Eigen::Vector3d;
  io::AnalysisFile a;
  a.format = io::AnalysisFormat::kAnalysis;
  a.video = {"clip.mp4", spec.fps, spec.video_width, spec.video_height, spec.num_frames};
  a.camera = SyntheticCamera(spec);
  a.athlete = {1.70, 60.0, io::Sex::kFemale};
  const Camera camera(CameraIntrinsics{spec.video_width,
                                       spec.video_height,
                                       a.camera.fx,
                                       a.camera.fy,
                                       a.camera.cx,
                                       a.camera.cy,
                                       {0, 0, 0, 0, 0}},
                      CameraPose{1.1, -4.0 * std::numbers::pi / 180.0, 0.0});
  const double t0 = spec.takeoff_frame / spec.fps, t1 = spec.landing_frame / spec.fps;
  const double flight = t1 - t0;
  const double vz = kGravity * flight / 2.0, vx = 1.2;
  const double deg = std::numbers::pi / 180.0;
  a.frames.reserve(static_cast<size_t>(spec.num_frames));
  for (int k = 0; k < spec.num_frames; ++k) {
    const double t = k / spec.fps;
    io::FrameRecord& f = a.frames.emplace_back();  // filled in place (no copy of empty optionals)
    f.frame = k;
    f.time_s = t;
    if (spec.lost_frames.count(k)) {
      f.status = io::FrameStatus::kLost;
      f.confidence = 0.0;
      f.phase = io::Phase::kOther;
      continue;
    }
    f.status = io::FrameStatus::kTracked;
    f.confidence = spec.unsure_frames.count(k) ? 0.3 : 0.95;
    const double s = std::clamp((t - t0) / flight, 0.0, 1.0);
    const bool in_flight = t > t0 && t < t1;
    Vector3d pelvis(-0.6 + vx * std::clamp(t - t0, 0.0, flight), 4.0, kStandingPelvisM);
    if (in_flight) pelvis.z() += vz * (t - t0) - 0.5 * kGravity * (t - t0) * (t - t0);
    const double hip = 70.0 * deg * std::sin(std::numbers::pi * s);
    const double knee = 100.0 * deg * std::sin(std::numbers::pi * s);
    const double arm = 150.0 * deg * std::sin(std::numbers::pi * s);
    const double pitch = -spec.somersault_deg * deg * s;
    // Local frame: x forward, y left, z up; the athlete faces world +x.
    const Eigen::Matrix3d r = Eigen::AngleAxisd(pitch, Vector3d::UnitY()).toRotationMatrix();
    std::array<Vector3d, kNumKeypoints> local;
    const auto down = [](double angle) { return Vector3d(std::sin(angle), 0.0, -std::cos(angle)); };
    local[0] = Vector3d::Zero();
    for (int side = 0; side < 2; ++side) {
      const double y = side == 0 ? 0.1 : -0.1;
      const int base = side == 0 ? 1 : 5;
      local[base] = Vector3d(0, y, 0);
      local[base + 1] = local[base] + 0.45 * down(hip);
      local[base + 2] = local[base + 1] + 0.42 * down(hip - knee);
      local[base + 3] =
          local[base + 2] + 0.15 * Vector3d(std::cos(hip - knee), 0, std::sin(hip - knee));
    }
    local[9] = Vector3d(0, 0, 0.5);
    local[10] = local[9] + Vector3d(0, 0, 0.18);
    for (int side = 0; side < 2; ++side) {
      const double y = side == 0 ? 0.18 : -0.18;
      const int base = side == 0 ? 11 : 14;
      local[base] = local[9] + Vector3d(0, y, 0);
      local[base + 1] = local[base] + 0.28 * down(arm);
      local[base + 2] = local[base + 1] + 0.25 * down(arm + 20.0 * deg);
    }
    io::Keypoints3d kp3;
    io::Keypoints2d kp2;
    for (int m = 0; m < kNumKeypoints; ++m) {
      kp3[m] = pelvis + r * local[m];
      kp2[m] = camera.Project(kp3[m]).value_or(Eigen::Vector2d::Zero());
    }
    f.keypoints_3d = kp3;
    f.keypoints_2d = kp2;
    f.com = pelvis + r * Vector3d(0.02, 0, 0.1);
    f.principal_axis = r * Vector3d::UnitZ();
    f.phase = in_flight ? io::Phase::kFlight : t <= t0 ? io::Phase::kStand : io::Phase::kLanding;
    const ReportedAnglesDeg angles = JointAnglesDegFromKeypoints(kp3);
    for (int i = 0; i < kNumReportedAngles; ++i) {
      if (std::isfinite(angles[i]))
        f.joint_angles_deg[std::string(kReportedAngleNames[i])] = angles[i];
    }
  }
  io::JumpRecord j;
  j.skill = io::Skill::kTuckJump;
  j.skill_confidence = 0.9;
  j.start_frame = std::max(0, spec.takeoff_frame - 10);
  j.takeoff_frame = spec.takeoff_frame;
  j.landing_frame = spec.landing_frame;
  j.end_frame = std::min(spec.num_frames - 1, spec.landing_frame + 10);
  j.takeoff_time_s = t0;
  j.landing_time_s = t1;
  j.flight_time_s = flight;
  j.takeoff_velocity_mps = Eigen::Vector3d(vx, 0.0, vz);
  j.takeoff_speed_mps = std::hypot(vx, vz);
  j.takeoff_angle_deg = std::atan2(vz, vx) / deg;
  j.height_m = vz * vz / (2 * kGravity);
  j.height_from_flight_time_m = kGravity * flight * flight / 8.0;
  j.com_peak_height_m = kStandingPelvisM + 0.1 + j.height_m;
  j.distance_m = vx * flight;
  j.somersault_deg = spec.somersault_deg;
  j.max_split_deg = 20.0;
  j.base_of_support_at_takeoff_m = 0.25;
  for (double angle = 20.0; angle <= 80.0; angle += 5.0) {
    const double v = j.takeoff_speed_mps;
    const double up = v * std::sin(angle * deg), across = v * std::cos(angle * deg);
    j.what_if.push_back(
        {angle, up * up / (2 * kGravity), across * 2 * up / kGravity, 2 * up / kGravity, std::nullopt});
  }
  j.optimum_angle_deg = 80.0;
  j.advice = "Jump more steeply.";
  j.rests_on_lost_frames = false;
  j.num_lost_flight_frames = 0;
  for (int k : spec.lost_frames) {
    if (k >= j.takeoff_frame && k <= j.landing_frame) {
      j.rests_on_lost_frames = true;
      j.num_lost_flight_frames = *j.num_lost_flight_frames + 1;
    }
  }
  a.jumps.push_back(j);
  return a;
}

// Writes an H.264 test video: a grey room with a frame counter stripe.
inline void WriteTestVideo(const std::string& path, int frames, int width, int height, double fps) {
  io::VideoSink sink(path, width, height, fps);
  cv::Mat image(height, width, CV_8UC3);
  for (int k = 0; k < frames; ++k) {
    image.setTo(cv::Scalar(90, 100, 110));
    cv::rectangle(image, cv::Rect(0, height * 3 / 4, width, height / 4), cv::Scalar(60, 80, 120),
                  cv::FILLED);
    cv::rectangle(image, cv::Rect((k * 4) % width, 0, 8, 8), cv::Scalar(255, 255, 255), cv::FILLED);
    sink.Write(image);
  }
  sink.Close();
}

}  // namespace takeoff::testing
