// Silhouette accuracy over a set of synthetic clips: for every clip folder
// (clip.mp4 and masks/NNNN.png, as `takeoff synth` writes them) learns the
// background from the clip, computes the silhouette of every frame and
// prints the mean per-frame IoU against the true masks, the missed and extra
// pixels (as shares of the true silhouette's area), then the mean over clips
// and the worst clip.
//
// Usage: silhouette_accuracy DEVSET_DIR [--dump DIR] [--oracle-background] [--only TEXT]
//                            [--set NAME=VALUE]... [--learn NAME=VALUE]... [--learner-summary]
//   --dump DIR            writes each clip's learned background and every 10th
//                         frame beside its error map (white: hit, red: missed,
//                         blue: extra), and the athlete zoomed 4 times (frame,
//                         background, error map)
//   --oracle-background   a diagnostic: the background is the per-pixel median
//                         of the frames where the true mask (grown by 2 px)
//                         leaves the pixel uncovered, so that the silhouette
//                         stage is scored apart from background learning
//   --only TEXT           only the clips whose folder name contains TEXT
//   --set NAME=VALUE      sets a numeric field of vision::EvidenceOptions (a sweep)
//   --learn NAME=VALUE    sets a numeric field of vision::BackgroundLearnerOptions
//   --learner-summary     prints each clip's BackgroundSummary to stderr
// A frame whose true and computed silhouettes are both empty scores 1.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "takeoff/core/error.h"
#include "takeoff/io/video_source.h"
#include "takeoff/vision/background.h"
#include "takeoff/vision/evidence.h"

namespace {

namespace fs = std::filesystem;
using takeoff::vision::BackgroundLearner;
using takeoff::vision::BackgroundModel;

struct Flags {
  std::string devset;
  std::string dump;
  std::string only;
  bool oracle = false;
  bool summary = false;
  takeoff::vision::EvidenceOptions options;
  takeoff::vision::BackgroundLearnerOptions learner;
};

// Sets one numeric field of BackgroundLearnerOptions from NAME=VALUE (--learn).
void SetLearnerOption(const std::string& text, takeoff::vision::BackgroundLearnerOptions* options) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos) throw takeoff::UsageError("--learn wants NAME=VALUE, got '" + text + "'");
  const std::string name = text.substr(0, eq);
  const float value = std::stof(text.substr(eq + 1));
  struct Field {
    const char* name;
    float* value;
  };
  const Field fields[] = {
      {"min_sigma", &options->min_sigma},
      {"change_sigmas", &options->change_sigmas},
      {"stable_fraction", &options->stable_fraction},
      {"never_seen_sigmas", &options->never_seen_sigmas},
      {"enclosure_fraction", &options->enclosure_fraction},
      {"min_change_fraction", &options->min_change_fraction},
  };
  for (const Field& field : fields) {
    if (name == field.name) {
      *field.value = value;
      return;
    }
  }
  if (name == "max_samples") {
    options->max_samples = static_cast<int>(value);
    return;
  }
  if (name == "second_passes") {
    options->second_passes = static_cast<int>(value);
    return;
  }
  if (name == "second_pass_margin") {
    options->second_pass_margin = static_cast<int>(value);
    return;
  }
  if (name == "second_pass_share") {
    options->second_pass_share = value;
    return;
  }
  throw takeoff::UsageError("--learn: unknown option '" + name + "'");
}

// Sets one numeric field of EvidenceOptions from NAME=VALUE (--set).
void SetOption(const std::string& text, takeoff::vision::EvidenceOptions* options) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos) throw takeoff::UsageError("--set wants NAME=VALUE, got '" + text + "'");
  const std::string name = text.substr(0, eq);
  const float value = std::stof(text.substr(eq + 1));
  struct Field {
    const char* name;
    float* value;
  };
  const Field fields[] = {
      {"strong_sigmas", &options->strong_sigmas},
      {"min_seed_contrast", &options->min_seed_contrast},
      {"weak_sigmas", &options->weak_sigmas},
      {"min_weak_contrast", &options->min_weak_contrast},
      {"shadow_min_ratio", &options->shadow_min_ratio},
      {"shadow_max_ratio", &options->shadow_max_ratio},
      {"shadow_chroma_sigmas", &options->shadow_chroma_sigmas},
      {"min_region_fraction", &options->min_region_fraction},
      {"max_hole_fraction", &options->max_hole_fraction},
      {"fragment_margin", &options->fragment_margin},
      {"shadow_piece_share", &options->shadow_piece_share},
      {"appearance_min_samples", &options->appearance_min_samples},
      {"outline_chroma_weight", &options->outline_chroma_weight},
  };
  for (const Field& field : fields) {
    if (name == field.name) {
      *field.value = value;
      return;
    }
  }
  if (name == "reclaim_shadow_pieces") {
    options->reclaim_shadow_pieces = value != 0.0f;
    return;
  }
  if (name == "appearance_model") {
    options->appearance_model = value != 0.0f;
    return;
  }
  if (name == "peel_outline") {
    options->peel_outline = value != 0.0f;
    return;
  }
  if (name == "refine_outline") {
    options->refine_outline = value != 0.0f;
    return;
  }
  throw takeoff::UsageError("--set: unknown option '" + name + "'");
}

struct ClipResult {
  std::string name;
  double iou = 0;
  double worst_frame = 1;
  double missed = 0;  // missed pixels over true pixels, summed over the clip
  double extra = 0;   // extra pixels over true pixels
  double missed_deep = 0;  // ... of them more than 1.5 px inside the true outline
  double extra_far = 0;    // ... more than 1.5 px outside it
  double background_error = 0;  // mean |learned - oracle| where the athlete ever was, levels
  int frames = 0;
  double fps = 0;
};

double Iou(const cv::Mat& a, const cv::Mat& b) {
  const int inter = cv::countNonZero(a & b);
  const int uni = cv::countNonZero(a | b);
  return uni == 0 ? 1.0 : static_cast<double>(inter) / uni;
}

cv::Mat ReadMask(const fs::path& dir, int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "%04d.png", frame);
  const cv::Mat truth = cv::imread((dir / "masks" / name).string(), cv::IMREAD_GRAYSCALE);
  if (truth.empty()) {
    throw takeoff::InputError("missing true mask " + (dir / "masks" / name).string());
  }
  return truth > 0;
}

// The per-pixel median of the frames in which the grown true mask leaves the
// pixel free (the learned median where it never does); `ever` gets the
// pixels some true mask covers.
cv::Mat OracleBackground(const std::vector<cv::Mat>& frames, const std::vector<cv::Mat>& masks,
                         const cv::Mat& fallback, cv::Mat* ever) {
  const int rows = frames.front().rows, cols = frames.front().cols;
  std::vector<cv::Mat> grown(masks.size());
  *ever = cv::Mat::zeros(rows, cols, CV_8UC1);
  for (size_t k = 0; k < masks.size(); ++k) {
    cv::dilate(masks[k], grown[k], cv::Mat(), cv::Point(-1, -1), 2);
    *ever |= masks[k];
  }
  cv::Mat mean = fallback.clone();
  std::vector<float> values;
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      for (int c = 0; c < 3; ++c) {
        values.clear();
        for (size_t k = 0; k < frames.size(); ++k) {
          if (grown[k].at<uint8_t>(y, x) == 0) values.push_back(frames[k].at<cv::Vec3b>(y, x)[c]);
        }
        if (values.empty()) continue;
        auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
        std::nth_element(values.begin(), mid, values.end());
        mean.at<cv::Vec3f>(y, x)[c] = *mid;
      }
    }
  }
  return mean;
}

ClipResult RunClip(const fs::path& dir, const Flags& flags) {
  ClipResult result;
  result.name = dir.filename().string();
  const std::string video = (dir / "clip.mp4").string();
  BackgroundLearner learner(flags.learner);
  std::vector<cv::Mat> frames, masks;
  {
    auto source = takeoff::io::OpenVideo(video);
    cv::Mat frame;
    while (source->Read(&frame, nullptr)) {
      learner.Add(frame);
      frames.push_back(frame.clone());
      masks.push_back(ReadMask(dir, static_cast<int>(masks.size())));
    }
  }
  if (frames.empty()) throw takeoff::InputError("no frames in " + video);
  const auto start = std::chrono::steady_clock::now();
  takeoff::vision::BackgroundSummary summary;
  BackgroundModel model = learner.Learn(&summary);
  if (flags.summary) {
    std::fprintf(stderr,
                 "%s: samples %d, trusted %.4f, never uncovered %.4f, noise %.2f, relearned %.4f\n",
                 result.name.c_str(), summary.samples, summary.stable_fraction,
                 summary.unseen_fraction, summary.noise_sigma, summary.relearned_fraction);
  }
  const double learn_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  cv::Mat ever;
  const cv::Mat oracle = OracleBackground(frames, masks, model.mean(), &ever);
  {
    cv::Mat diff;
    cv::absdiff(model.mean(), oracle, diff);
    const cv::Scalar per_channel = cv::mean(diff, ever);
    result.background_error = (per_channel[0] + per_channel[1] + per_channel[2]) / 3.0;
  }
  if (flags.oracle) model = BackgroundModel(oracle, model.sigma().clone());
  if (!flags.dump.empty()) {
    cv::Mat bg;
    model.mean().convertTo(bg, CV_8UC3);
    cv::imwrite(flags.dump + "/" + result.name + "_bg.png", bg);
  }

  takeoff::vision::EvidenceExtractor extractor(model, flags.options);
  takeoff::vision::Evidence evidence;
  double sum = 0, missed = 0, extra = 0, truth_area = 0, seconds = learn_seconds;
  double missed_deep = 0, extra_far = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    const auto frame_start = std::chrono::steady_clock::now();
    extractor.Compute(frames[k], &evidence);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - frame_start).count();
    const cv::Mat& truth = masks[k];
    const cv::Mat found = evidence.silhouette > 0;
    const double iou = Iou(found, truth);
    missed += cv::countNonZero(truth & ~found);
    extra += cv::countNonZero(found & ~truth);
    {
      // Where the errors lie: on the true outline (within 1.5 px, what mixed
      // pixels and a 1 px offset give) or beyond it.
      cv::Mat inside, outside;
      cv::distanceTransform(truth, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      cv::distanceTransform(~truth, outside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      missed_deep += cv::countNonZero((inside > 1.5) & ~found);
      extra_far += cv::countNonZero((outside > 1.5) & found);
    }
    truth_area += cv::countNonZero(truth);
    if (!flags.dump.empty() && k % 10 == 0) {
      // frame | computed (white) over truth (red where missed, blue where extra)
      cv::Mat overlay(frames[k].size(), CV_8UC3, cv::Scalar::all(0));
      overlay.setTo(cv::Scalar(255, 255, 255), found & truth);
      overlay.setTo(cv::Scalar(0, 0, 255), ~found & truth);
      overlay.setTo(cv::Scalar(255, 0, 0), found & ~truth);
      cv::Mat both;
      cv::hconcat(frames[k], overlay, both);
      char name[32];
      std::snprintf(name, sizeof(name), "_%04zu.png", k);
      cv::imwrite(flags.dump + "/" + result.name + name, both);
      // ... and the athlete zoomed 4 times: frame, background, error map.
      const cv::Rect all(0, 0, frames[k].cols, frames[k].rows);
      cv::Rect box = cv::boundingRect(found | truth);
      if (box.area() > 0) {
        box = cv::Rect(box.x - 6, box.y - 6, box.width + 12, box.height + 12) & all;
        cv::Mat bg, zoom;
        model.mean().convertTo(bg, CV_8UC3);
        cv::hconcat(std::vector<cv::Mat>{frames[k](box), bg(box), overlay(box)}, zoom);
        cv::resize(zoom, zoom, cv::Size(), 4, 4, cv::INTER_NEAREST);
        std::snprintf(name, sizeof(name), "_%04zu_zoom.png", k);
        cv::imwrite(flags.dump + "/" + result.name + name, zoom);
      }
    }
    sum += iou;
    result.worst_frame = std::min(result.worst_frame, iou);
    ++result.frames;
  }
  result.iou = sum / result.frames;
  result.missed = missed / std::max(truth_area, 1.0);
  result.extra = extra / std::max(truth_area, 1.0);
  result.missed_deep = missed_deep / std::max(truth_area, 1.0);
  result.extra_far = extra_far / std::max(truth_area, 1.0);
  result.fps = result.frames / std::max(seconds, 1e-9);
  return result;
}

Flags ParseFlags(int argc, char** argv) {
  Flags flags;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--dump" && i + 1 < argc) {
      flags.dump = argv[++i];
    } else if (arg == "--only" && i + 1 < argc) {
      flags.only = argv[++i];
    } else if (arg == "--set" && i + 1 < argc) {
      SetOption(argv[++i], &flags.options);
    } else if (arg == "--learn" && i + 1 < argc) {
      SetLearnerOption(argv[++i], &flags.learner);
    } else if (arg == "--learner-summary") {
      flags.summary = true;
    } else if (arg == "--oracle-background") {
      flags.oracle = true;
    } else if (flags.devset.empty() && arg.rfind("--", 0) != 0) {
      flags.devset = arg;
    } else {
      throw takeoff::UsageError("unknown or incomplete argument '" + arg + "'");
    }
  }
  if (flags.devset.empty()) throw takeoff::UsageError("no DEVSET_DIR given");
  return flags;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Flags flags = ParseFlags(argc, argv);
    if (!flags.dump.empty()) fs::create_directories(flags.dump);
    std::vector<fs::path> clips;
    for (const auto& entry : fs::directory_iterator(flags.devset)) {
      if (!fs::exists(entry.path() / "clip.mp4")) continue;
      if (entry.path().filename().string().find(flags.only) == std::string::npos) continue;
      clips.push_back(entry.path());
    }
    std::sort(clips.begin(), clips.end());
    if (clips.empty()) throw takeoff::InputError("no clips in '" + flags.devset + "'");
    std::printf("%-24s %7s %8s %7s %7s %7s %7s %8s %7s %7s\n", "clip", "IoU", "worst fr",
                "missed", "deep", "extra", "far", "bg err", "frames", "fps");
    double sum = 0, worst = 1;
    std::string worst_name;
    for (const auto& dir : clips) {
      const ClipResult r = RunClip(dir, flags);
      std::printf("%-24s %7.4f %8.4f %7.4f %7.4f %7.4f %7.4f %8.2f %7d %7.1f\n", r.name.c_str(),
                  r.iou, r.worst_frame, r.missed, r.missed_deep, r.extra, r.extra_far,
                  r.background_error, r.frames, r.fps);
      std::fflush(stdout);
      sum += r.iou;
      if (r.iou < worst) {
        worst = r.iou;
        worst_name = r.name;
      }
    }
    std::printf("mean IoU %.4f over %zu clips; worst clip %s %.4f%s\n", sum / clips.size(),
                clips.size(), worst_name.c_str(), worst,
                flags.oracle ? " (oracle background)" : "");
  } catch (const takeoff::Error& e) {
    std::fprintf(stderr, "silhouette_accuracy: %s\n", e.what());
    std::fprintf(stderr,
                 "usage: silhouette_accuracy DEVSET_DIR [--dump DIR] [--oracle-background] "
                 "[--only TEXT] [--set NAME=VALUE]... [--learn NAME=VALUE]... [--learner-summary]\n");
    return static_cast<int>(e.code());
  }
  return 0;
}
