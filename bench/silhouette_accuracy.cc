// Silhouette accuracy over a set of synthetic clips: for every clip folder
// (clip.mp4 and masks/NNNN.png, as `takeoff synth` writes them) learns the
// background from the clip, computes the silhouette of every frame and
// prints the mean per-frame IoU against the true masks, then the mean over
// clips and the worst clip.
//
// Usage: silhouette_accuracy DEVSET_DIR [DUMP_DIR]   (e.g. out/devset)
// With DUMP_DIR, writes each clip's learned background and every 10th frame
// beside its error map (white: hit, red: missed, blue: extra).
// A frame whose true and computed silhouettes are both empty scores 1.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "takeoff/core/error.h"
#include "takeoff/io/video_source.h"
#include "takeoff/vision/background.h"
#include "takeoff/vision/evidence.h"

namespace {

struct ClipResult {
  std::string name;
  double iou = 0;
  double worst_frame = 1;
  int frames = 0;
  double fps = 0;
};

double Iou(const cv::Mat& a, const cv::Mat& b) {
  const int inter = cv::countNonZero(a & b);
  const int uni = cv::countNonZero(a | b);
  return uni == 0 ? 1.0 : static_cast<double>(inter) / uni;
}

ClipResult RunClip(const std::filesystem::path& dir, const char* dump) {
  using takeoff::vision::BackgroundLearner;
  ClipResult result;
  result.name = dir.filename().string();
  const std::string video = (dir / "clip.mp4").string();
  BackgroundLearner learner;
  cv::Mat frame;
  {
    auto source = takeoff::io::OpenVideo(video);
    while (source->Read(&frame, nullptr)) learner.Add(frame);
  }
  const auto start = std::chrono::steady_clock::now();
  const takeoff::vision::BackgroundModel model = learner.Learn();
  takeoff::vision::EvidenceExtractor extractor(model);
  if (dump != nullptr) {
    cv::Mat bg;
    model.mean().convertTo(bg, CV_8UC3);
    cv::imwrite(std::string(dump) + "/" + result.name + "_bg.png", bg);
  }
  takeoff::vision::Evidence evidence;
  auto source = takeoff::io::OpenVideo(video);
  double sum = 0;
  char name[32];
  while (source->Read(&frame, nullptr)) {
    extractor.Compute(frame, &evidence);
    std::snprintf(name, sizeof(name), "%04d.png", result.frames);
    const cv::Mat truth = cv::imread((dir / "masks" / name).string(), cv::IMREAD_GRAYSCALE);
    if (truth.empty()) throw takeoff::InputError("missing true mask " + (dir / "masks" / name).string());
    const double iou = Iou(evidence.silhouette > 0, truth > 0);
    if (dump != nullptr && result.frames % 10 == 0) {
      // frame | computed (white) over truth (red where missed, blue where extra)
      cv::Mat overlay(frame.size(), CV_8UC3, cv::Scalar::all(0));
      overlay.setTo(cv::Scalar(255, 255, 255), (evidence.silhouette > 0) & (truth > 0));
      overlay.setTo(cv::Scalar(0, 0, 255), (evidence.silhouette == 0) & (truth > 0));
      overlay.setTo(cv::Scalar(255, 0, 0), (evidence.silhouette > 0) & (truth == 0));
      cv::Mat both;
      cv::hconcat(frame, overlay, both);
      cv::imwrite(std::string(dump) + "/" + result.name + "_" + name, both);
    }
    sum += iou;
    result.worst_frame = std::min(result.worst_frame, iou);
    ++result.frames;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.iou = result.frames > 0 ? sum / result.frames : 0.0;
  result.fps = result.frames / std::max(seconds, 1e-9);
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: silhouette_accuracy DEVSET_DIR [DUMP_DIR]\n");
    return 2;
  }
  try {
    std::vector<std::filesystem::path> clips;
    for (const auto& entry : std::filesystem::directory_iterator(argv[1])) {
      if (std::filesystem::exists(entry.path() / "clip.mp4")) clips.push_back(entry.path());
    }
    std::sort(clips.begin(), clips.end());
    if (clips.empty()) throw takeoff::InputError(std::string("no clips in '") + argv[1] + "'");
    std::printf("%-28s %7s %11s %7s %8s\n", "clip", "IoU", "worst frame", "frames", "fps");
    double sum = 0, worst = 1;
    std::string worst_name;
    for (const auto& dir : clips) {
      const ClipResult r = RunClip(dir, argc == 3 ? argv[2] : nullptr);
      std::printf("%-28s %7.4f %11.4f %7d %8.1f\n", r.name.c_str(), r.iou, r.worst_frame,
                  r.frames, r.fps);
      std::fflush(stdout);
      sum += r.iou;
      if (r.iou < worst) {
        worst = r.iou;
        worst_name = r.name;
      }
    }
    std::printf("mean IoU %.4f over %zu clips; worst clip %s %.4f\n", sum / clips.size(),
                clips.size(), worst_name.c_str(), worst);
  } catch (const takeoff::Error& e) {
    std::fprintf(stderr, "silhouette_accuracy: %s\n", e.what());
    return static_cast<int>(e.code());
  }
  return 0;
}
