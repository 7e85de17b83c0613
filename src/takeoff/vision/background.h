#pragma once

// The static background behind the athlete, learned without an empty frame.
//
// A BackgroundModel holds, per pixel, the expected BGR colour of the empty
// scene and the standard deviation of its sensor and compression noise, both
// as CV_32FC3 in 8-bit units. It comes from one of:
//   - BackgroundLearner, fed frames of the clip (a file: every frame, of which
//     it keeps an evenly spaced subsample; a live camera: its first frames);
//   - an explicit image of the empty scene (BackgroundModel::FromImage);
// and can be updated slowly where there is no person (Update, for cameras).
//
// Learning. A pixel the athlete never touches shows one colour in every
// sample (up to noise); its background is the per-pixel median and its noise
// the per-pixel median absolute deviation. Pixels that change during the clip
// are ambiguous: an athlete who stands still for most of the clip is the
// temporal median there. Those pixels are resolved from the outside in: each
// takes the sample closest to the background of its already resolved
// neighbours (so a wall revealed in only a few frames wins over the athlete
// who covered it in most), or, when no sample comes close, the neighbours'
// colour (a spot the athlete never uncovered). A second pass finds the
// athlete in every kept sample with that model and takes each pixel's
// median over the samples that leave it free (athlete dilated, cast
// shadows excluded).

#include <opencv2/core.hpp>
#include <vector>

namespace takeoff::vision {

// The per-pixel background colour and noise of a static scene.
class BackgroundModel {
 public:
  // An empty model (empty() is true).
  BackgroundModel() = default;
  // Takes `mean` and `sigma` (CV_32FC3, same size; sigma > 0).
  BackgroundModel(cv::Mat mean, cv::Mat sigma);

  // A model from an image of the empty scene (CV_8UC3). Its noise is unknown:
  // every pixel gets `sigma` (8-bit units, > 0) until Update() refines it.
  static BackgroundModel FromImage(const cv::Mat& bgr, float sigma = 2.5f);

  // Blends `bgr` (CV_8UC3, the model's size) into the model at `rate` (0..1)
  // where `foreground` (CV_8UC1) is zero: the slow update of a live camera.
  void Update(const cv::Mat& bgr, const cv::Mat& foreground, float rate);

  // Expected colour of the empty scene, BGR, CV_32FC3, 8-bit units.
  const cv::Mat& mean() const { return mean_; }
  // Noise standard deviation per pixel and channel, CV_32FC3, > 0.
  const cv::Mat& sigma() const { return sigma_; }
  // Size of the images the model describes.
  cv::Size size() const { return mean_.size(); }
  // True when the model holds nothing.
  bool empty() const { return mean_.empty(); }

 private:
  cv::Mat mean_;
  cv::Mat sigma_;
  cv::Mat scratch_;  // Update()'s working buffer
};

// How BackgroundLearner samples the clip and resolves changing pixels.
struct BackgroundLearnerOptions {
  int max_samples = 48;              // frames kept (evenly spaced over what was fed), >= 3
  float min_sigma = 1.0f;            // floor of the per-pixel noise, 8-bit units, > 0
  float change_sigmas = 4.0f;        // a sample further than this many noise std-devs from the
                                     // median counts as a change, > 0
  float stable_fraction = 0.95f;     // a pixel is stable when at least this fraction of the
                                     // samples agree with its median, in (0.5, 1]
  float never_seen_sigmas = 12.0f;   // a changing pixel whose closest sample is further than this
                                     // from its neighbours' background is never uncovered and
                                     // takes their colour, > 0
  float enclosure_fraction = 0.3333f;  // a stable pixel with changing pixels both above and below
                                       // it within this share of the image height is not a
                                       // seed (a front view's still legs between the moving
                                       // hips and feet), (0, 1]
  float min_change_fraction = 0.0005f;  // ... counting only changing pieces of at least this share
                                        // of the image (not compression speckle), [0, 1)
  int second_passes = 2;             // learn again this many times from each sample's pixels
                                     // outside the athlete found in it with the previous
                                     // background (dilated), >= 0 (0: off)
  int second_pass_margin = 2;        // ... by this many pixels, >= 0
  float second_pass_share = 0.25f;   // a pixel needs at least this share of the samples free
                                     // to be learned again, (0, 1]
  void Check() const;                // throws InvalidOptions naming the field
};

// What a learner found.
struct BackgroundSummary {
  int frames_fed = 0;          // frames given to Add()
  int samples = 0;             // frames kept and used
  double stable_fraction = 0;  // share of pixels trusted from the start: stable (the samples
                               // agree), not between moving parts, joined to the border
  double unseen_fraction = 0;  // share of pixels never uncovered (filled from neighbours)
  float noise_sigma = 0;       // median per-pixel noise std-dev, 8-bit units
  double relearned_fraction = 0;  // share of pixels the second passes changed by over 4 noise
                                  // std-devs (summed over the passes)
};

// Learns a BackgroundModel from frames of a clip. Not copyable.
class BackgroundLearner {
 public:
  // How to learn (see BackgroundLearnerOptions).
  using Options = BackgroundLearnerOptions;

  // Throws InvalidOptions for bad options.
  explicit BackgroundLearner(const Options& options = {});
  BackgroundLearner(const BackgroundLearner&) = delete;
  BackgroundLearner& operator=(const BackgroundLearner&) = delete;

  // Offers one frame (CV_8UC3, all of one size; InputError naming both sizes
  // otherwise). Keeps every stride-th frame; when full, drops every other
  // kept frame and doubles the stride, so the kept frames span the clip.
  void Add(const cv::Mat& bgr);
  // Number of frames kept so far.
  int samples() const { return static_cast<int>(samples_.size()); }

  // Builds the model from the kept frames (at least one; InputError
  // otherwise) and fills `summary` when given.
  BackgroundModel Learn(BackgroundSummary* summary = nullptr) const;

 private:
  // The first pass: the model from the samples alone (steps 1-3 of Learn).
  BackgroundModel LearnFirst(BackgroundSummary* summary) const;
  // The second pass over `first`: each pixel's median over the samples in
  // which the athlete found with `first` (dilated) leaves it free.
  BackgroundModel LearnAgain(const BackgroundModel& first, BackgroundSummary* summary) const;

  Options options_;
  std::vector<cv::Mat> samples_;
  int stride_ = 1;
  int fed_ = 0;
};

}  // namespace takeoff::vision
