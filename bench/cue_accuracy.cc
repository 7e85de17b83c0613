// "The detector alone" over a set of synthetic clips (docs/cue.md): MoveNet's
// decoded keypoints, no tracker, against each clip's truth.json.
//
// Usage: cue_accuracy DEVSET_DIR [--model lightning|thunder] [--only TEXT]
//
// Two crops per frame are scored:
//   own    the authors' cropping (cue/crop.h): the whole frame first, then a
//          square on the previous frame's own detection (what "the detector
//          alone" means);
//   truth  a square on the true keypoints of the frame (1.5 x their larger
//          extent): a stand-in for a tracker that predicts the crop well.
// The error of a frame is the mean image distance over the 12 keypoints that
// correspond (cue::ToKeypoint), in pixels; a clip's error is the mean over its
// frames with true keypoints; every frame counts (the detector never says
// "lost"). "found" is the share of frames whose torso is seen (a hip and a
// shoulder scoring above 0.2, the authors' test), the detector's own notion of
// tracking; salto clips (name containing "salto" or "flic_flac") are also
// summed apart. Then each keypoint's mean error and mean offset (a
// systematic offset is a difference of definition between COCO's points and
// our joint centres, which a fusion can learn).

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "takeoff/core/error.h"
#include "takeoff/cue/crop.h"
#include "takeoff/cue/keypoint_detector.h"
#include "takeoff/io/analysis_file.h"

namespace {

namespace fs = std::filesystem;
using takeoff::cue::CocoKeypoint;
using takeoff::cue::Detection;
using takeoff::cue::KeypointDetector;
using takeoff::cue::SquareCrop;

struct Sums {
  double own_error = 0, truth_error = 0;
  // Per COCO keypoint, own crop: summed error and signed offsets (detected - true), px.
  std::array<double, takeoff::cue::kNumCocoKeypoints> joint_error{}, joint_dx{}, joint_dy{};
  long frames = 0, own_found = 0;
  double seconds = 0;
  long runs = 0;
  void Add(const Sums& s) {
    own_error += s.own_error;
    for (int k = 0; k < takeoff::cue::kNumCocoKeypoints; ++k) {
      joint_error[k] += s.joint_error[k];
      joint_dx[k] += s.joint_dx[k];
      joint_dy[k] += s.joint_dy[k];
    }
    truth_error += s.truth_error;
    frames += s.frames;
    own_found += s.own_found;
    seconds += s.seconds;
    runs += s.runs;
  }
};

// Mean error over the corresponding keypoints; adds each one's error and offset to `sums`.
double FrameError(const Detection& d, const takeoff::io::Keypoints2d& truth, Sums* sums) {
  double sum = 0;
  int n = 0;
  for (int c = 0; c < takeoff::cue::kNumCocoKeypoints; ++c) {
    const auto ours = takeoff::cue::ToKeypoint(static_cast<CocoKeypoint>(c));
    if (!ours) continue;
    const Eigen::Vector2d& t = truth[static_cast<int>(*ours)];
    const double dx = d.keypoints[c].x - t.x(), dy = d.keypoints[c].y - t.y();
    const double e = std::hypot(dx, dy);
    if (sums) {
      sums->joint_error[c] += e;
      sums->joint_dx[c] += dx;
      sums->joint_dy[c] += dy;
    }
    sum += e;
    ++n;
  }
  return sum / n;
}

bool TorsoSeen(const Detection& d) {
  const auto s = [&](CocoKeypoint k) { return d.keypoints[static_cast<int>(k)].score > 0.2f; };
  return (s(CocoKeypoint::kLeftHip) || s(CocoKeypoint::kRightHip)) &&
         (s(CocoKeypoint::kLeftShoulder) || s(CocoKeypoint::kRightShoulder));
}

SquareCrop TruthCrop(const takeoff::io::Keypoints2d& truth) {
  double lo_x = 1e18, lo_y = 1e18, hi_x = -1e18, hi_y = -1e18;
  for (const Eigen::Vector2d& p : truth) {
    lo_x = std::min(lo_x, p.x());
    hi_x = std::max(hi_x, p.x());
    lo_y = std::min(lo_y, p.y());
    hi_y = std::max(hi_y, p.y());
  }
  return {0.5 * (lo_x + hi_x), 0.5 * (lo_y + hi_y),
          std::max(1.5 * std::max(hi_x - lo_x, hi_y - lo_y), 32.0)};
}

Sums RunClip(const fs::path& dir, KeypointDetector* detector) {
  const takeoff::io::AnalysisFile truth =
      takeoff::io::ReadAnalysisFile((dir / "truth.json").string());
  cv::VideoCapture video((dir / "clip.mp4").string());
  if (!video.isOpened()) throw takeoff::InputError("cannot open " + (dir / "clip.mp4").string());
  Sums sums;
  cv::Mat frame;
  bool first = true;
  SquareCrop crop;
  for (size_t index = 0; video.read(frame) && index < truth.frames.size(); ++index) {
    if (first) crop = takeoff::cue::WholeFrameCrop(frame.size());
    first = false;
    const auto start = std::chrono::steady_clock::now();
    const Detection& own = detector->Detect(frame, crop);
    sums.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++sums.runs;
    const auto& keypoints = truth.frames[index].keypoints_2d;
    const bool found = TorsoSeen(own);
    if (keypoints) {
      sums.own_error += FrameError(own, *keypoints, &sums);
      sums.own_found += found ? 1 : 0;
      ++sums.frames;
    }
    crop = takeoff::cue::FollowingCrop(own, frame.size());
    if (keypoints) {
      const Detection& guided = detector->Detect(frame, TruthCrop(*keypoints));
      sums.truth_error += FrameError(guided, *keypoints, nullptr);
    }
  }
  return sums;
}

void Print(const char* name, const Sums& s) {
  std::printf("%-28s %6ld %10.2f %10.2f %8.1f %%\n", name, s.frames,
              s.frames ? s.own_error / s.frames : 0.0, s.frames ? s.truth_error / s.frames : 0.0,
              s.frames ? 100.0 * s.own_found / s.frames : 0.0);
}

int Run(int argc, char** argv) {
  std::string devset, only;
  takeoff::cue::MovenetModel model = takeoff::cue::MovenetModel::kLightning;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--model" && i + 1 < argc) {
      const std::string m = argv[++i];
      if (m == "thunder") {
        model = takeoff::cue::MovenetModel::kThunder;
      } else if (m != "lightning") {
        throw takeoff::UsageError("--model wants lightning or thunder, got '" + m + "'");
      }
    } else if (arg == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (devset.empty() && arg[0] != '-') {
      devset = arg;
    } else {
      throw takeoff::UsageError(
          "usage: cue_accuracy DEVSET_DIR [--model lightning|thunder] [--only TEXT]");
    }
  }
  if (devset.empty())
    throw takeoff::UsageError("usage: cue_accuracy DEVSET_DIR [--model lightning|thunder]");
  if (!fs::is_directory(devset)) throw takeoff::InputError("no folder " + devset);
  cv::setNumThreads(1);
  KeypointDetector::Options options;
  options.model = model;
  KeypointDetector detector(options);

  std::vector<fs::path> clips;
  for (const auto& entry : fs::directory_iterator(devset)) {
    if (fs::is_regular_file(entry.path() / "truth.json") &&
        fs::is_regular_file(entry.path() / "clip.mp4") &&
        entry.path().filename().string().find(only) != std::string::npos) {
      clips.push_back(entry.path());
    }
  }
  std::sort(clips.begin(), clips.end());
  if (clips.empty()) throw takeoff::InputError("no clips (truth.json + clip.mp4) in " + devset);

  std::printf("%s, detector alone, mean 2D error over the 12 corresponding keypoints (px)\n",
              std::string(takeoff::cue::ModelName(model)).c_str());
  std::printf("%-28s %6s %10s %10s %10s\n", "clip", "frames", "own crop", "truth crop", "found");
  Sums all, saltos;
  for (const fs::path& clip : clips) {
    const Sums s = RunClip(clip, &detector);
    Print(clip.filename().string().c_str(), s);
    all.Add(s);
    const std::string name = clip.filename().string();
    if (name.find("salto") != std::string::npos || name.find("flic_flac") != std::string::npos) {
      saltos.Add(s);
    }
  }
  Print("all clips (frame-weighted)", all);
  Print("salto clips", saltos);
  std::printf("per keypoint, own crop, all clips: mean error, mean offset detected - true (px)\n");
  for (int c = 0; c < takeoff::cue::kNumCocoKeypoints; ++c) {
    if (!takeoff::cue::ToKeypoint(static_cast<CocoKeypoint>(c)) || all.frames == 0) continue;
    std::printf("  %-16s %7.2f   dx %+6.2f dy %+6.2f\n",
                std::string(takeoff::cue::kCocoKeypointNames[c]).c_str(),
                all.joint_error[c] / all.frames, all.joint_dx[c] / all.frames,
                all.joint_dy[c] / all.frames);
  }
  std::printf("detector time per frame (crop + network + decode, 1 thread): %.2f ms\n",
              all.runs ? 1000.0 * all.seconds / all.runs : 0.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const takeoff::Error& e) {
    std::fprintf(stderr, "cue_accuracy: %s\n", e.what());
    return static_cast<int>(e.code());
  }
}
