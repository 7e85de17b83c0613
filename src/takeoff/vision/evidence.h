#pragma once

// The per-frame image evidence the tracker scores poses against: the
// athlete's silhouette (binary and soft), its distance transforms (for the
// silhouette and edge terms), the gradient (edge error, Equation 2) and the
// colour as hue, saturation and intensity (region error, Equation 3), plus
// per-frame status flags that say when the evidence cannot be trusted.
//
// Conventions: images are row-major with pixel centres at integer + 0.5
// (docs/formats.md); all buffers of an Evidence have the frame's size and are
// allocated on the first Compute() and reused afterwards (their data pointers
// do not change while the frame size stays the same); Compute() makes no heap
// allocation after the first frame (vision_benchmark counts them), except for
// the phase correlation of a frame in which a third of the picture changed.
//
// Foreground test, per pixel, against a BackgroundModel: the colour
// difference in units of that pixel's noise. A pixel darker than the
// background by a factor in [shadow_min_ratio, shadow_max_ratio] whose colour
// is the background's scaled by that factor (same chromaticity, to within the
// noise) is a cast shadow, not athlete. Strong pixels seed the silhouette and
// weak ones extend it (hysteresis); small specks are dropped; regions are
// grouped (a person in pieces), the athlete's group is chosen (the one
// followed from the previous frames, else the largest), pieces of "shadow"
// bordered mostly by the athlete are put back (dark clothing; once colour
// models of the athlete and of the cast shadows have been learned over the
// clip, a piece's colours weigh in as a log-likelihood ratio), the outline's mixed
// pixels are kept only when nearer in colour to the athlete nearby than to
// the background (coverage >= 1/2), and holes are filled. Distances are exact
// Euclidean. docs/vision.md has the details and the measured figures.

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "takeoff/vision/background.h"

namespace takeoff::vision {

// What went wrong with a frame, as flags the tracker can act on.
struct FrameStatus {
  bool moving_camera = false;    // the picture shifted against the background
  bool lighting_change = false;  // global brightness differs from the background's
  bool no_person = false;        // no foreground region large enough for a person
  bool several_people = false;   // more than one region large enough for a person
  bool cut_by_border = false;    // the athlete's region touches the image border
  float camera_shift_px = 0;     // estimated global shift against the background, pixels;
                                 // 0 (not estimated) unless min_changed_fraction of the
                                 // pixels changed
  float brightness_ratio = 1;    // median frame / background intensity
  float foreground_fraction = 0; // share of pixels in the silhouette
  int people = 0;                // regions large enough for a person
  cv::Rect athlete_box;          // bounding box of the silhouette (empty when none)
  // True when none of the flags is raised.
  bool ok() const {
    return !moving_camera && !lighting_change && !no_person && !several_people && !cut_by_border;
  }
};

// One frame's evidence; every buffer has the frame's size.
struct Evidence {
  cv::Mat silhouette;        // CV_8UC1, 255 = athlete, 0 = not
  cv::Mat foreground;        // CV_32FC1, probability in [0, 1] that a pixel is foreground
  cv::Mat distance_inside;   // CV_32FC1, inside the silhouette: distance to the nearest
                             // outside pixel (px); 0 outside
  cv::Mat distance_outside;  // CV_32FC1, outside: distance to the nearest silhouette pixel
                             // (px); 0 inside; width + height everywhere when the
                             // silhouette is empty
  cv::Mat gradient_magnitude;    // CV_32FC1, |Sobel gradient| of the intensity (0..1 per pixel)
  cv::Mat gradient_orientation;  // CV_32FC1, direction of the gradient in radians, [0, 2 pi)
  cv::Mat hue;               // CV_32FC1, radians in [0, 2 pi) (hexcone hue; 0 for greys)
  cv::Mat saturation;        // CV_32FC1, 1 - min(R, G, B) / I, in [0, 1]
  cv::Mat intensity;         // CV_32FC1, (R + G + B) / 3, in [0, 1]
  FrameStatus status;        // what to trust
};

// How EvidenceExtractor separates the athlete and judges the frame.
struct EvidenceOptions {
  float strong_sigmas = 6.0f;        // colour difference (noise std-devs) that seeds the
                                     // silhouette, > weak_sigmas
  float min_seed_contrast = 20.0f;   // a seed also differs from the background by this much,
                                     // Euclidean over B, G, R in 8-bit levels (compression
                                     // noise around a moving athlete is not in the
                                     // background's noise), >= 0
  float weak_sigmas = 3.5f;          // difference that extends a seeded region, > 0
  float min_weak_contrast = 10.0f;   // ... and at least this many levels (Euclidean over B, G,
                                     // R), >= 0
  float shadow_min_ratio = 0.4f;     // darkest shadow: frame / background brightness, (0, 1)
  float shadow_max_ratio = 0.95f;    // lightest shadow, in (shadow_min_ratio, 1]
  float shadow_chroma_sigmas = 3.0f; // chromaticity agreement of a shadow, noise std-devs, > 0
  float min_region_fraction = 0.0005f;  // specks smaller than this share of the image are
                                        // dropped, [0, 1)
  float person_fraction = 0.002f;    // a region of at least this share of the image and
  float person_relative = 0.2f;      // this share of the largest one counts as a person, (0, 1]
  float max_hole_fraction = 0.05f;   // holes up to this share of the silhouette's area are
                                     // filled (larger ones are gaps between limbs), [0, 1]
  float fragment_margin = 0.15f;     // fragments within this share of the athlete's box size
                                     // of the box are kept with it, >= 0
  float max_camera_shift_px = 1.5f;  // larger global shifts flag a moving camera, > 0
  float min_changed_fraction = 0.3f; // ... when at least this share of pixels differs, [0, 1]
  float max_brightness_change = 0.15f;  // |ratio - 1| above this flags a lighting change, > 0
  bool compensate_gain = true;       // scale the background by the brightness ratio
  bool reclaim_shadow_pieces = true;  // a shadow piece whose outline borders the athlete
  float shadow_piece_share = 0.5f;     // ... for at least this share is athlete (dark clothing
                                       // of the background's hue), (0, 1]
  bool appearance_model = true;        // learn the athlete's colours and the cast shadows' over
                                       // the clip and weigh a shadow piece by them too
  float appearance_min_samples = 400.0f;  // pixels each colour model needs before it is used, >= 0
  bool refine_outline = true;        // reclassify the outline's mixed pixels by the nearer colour
                                     // (athlete nearby or background): coverage >= 1/2
  float outline_chroma_weight = 0.5f;  // in that test, colour distances are w |d|^2 +
                                       // (1 - w) 3 Y(d)^2 (Y: Rec. 601 luma): the chroma
                                       // weighs w against the luma, which 4:2:0 video keeps at
                                       // full resolution while it smears the chroma across
                                       // edges; 1 = Euclidean over B, G, R; [0, 1]
  bool peel_outline = true;          // ... testing only the outer ring in each of its passes
                                     // (peeling the halo from outside in), not every pixel
                                     // within 2 px of the outline
  float update_rate = 0.0f;          // live cameras: blend rate of background pixels, [0, 1)
  void Check() const;                // throws InvalidOptions naming the field
};

// Computes Evidence frame after frame against one background. Keeps the
// previous silhouette to follow the same athlete. Not thread-safe; not copyable.
class EvidenceExtractor {
 public:
  // How to extract (see EvidenceOptions).
  using Options = EvidenceOptions;

  // Takes a copy of `background` (non-empty; UsageError otherwise).
  explicit EvidenceExtractor(const BackgroundModel& background, const Options& options = {});
  EvidenceExtractor(const EvidenceExtractor&) = delete;
  EvidenceExtractor& operator=(const EvidenceExtractor&) = delete;

  // Fills `evidence` for `bgr` (CV_8UC3 of the background's size; InputError
  // naming both sizes otherwise), reusing its buffers.
  void Compute(const cv::Mat& bgr, Evidence* evidence);

  // Forgets the previous silhouette (a cut in the video).
  void Reset();
  // The background in use (updated when update_rate > 0).
  const BackgroundModel& background() const { return background_; }
  // The last frame's pixels that differ from the background but passed the
  // shadow test (CV_8UC1, 255; those reclaimed as dark clothing included).
  const cv::Mat& shadow() const { return shadow_; }

 private:
  void ForegroundScores(float gain, Evidence* evidence);
  void SelectAthlete(const cv::Mat& bgr, Evidence* evidence);
  void RefineOutline(const cv::Mat& bgr, const cv::Rect& box, cv::Mat* silhouette);
  void EstimateCamera(const cv::Mat& bgr, Evidence* evidence);
  void Distances(Evidence* evidence);
  void UpdateInverseVariance();
  void Gradients(const cv::Mat& intensity);
  // Labels the connected components of `mask` (4- or 8-connected) into
  // `labels` (CV_32SC1, its size) from 1 and their statistics into stats_
  // (rows as cv::connectedComponentsWithStats); returns the labels + 1.
  int Label(const cv::Mat& mask, int connectivity, cv::Mat* labels);
  void Colour(const cv::Mat& bgr, Evidence* evidence);
  // Adds this frame's silhouette, less its outline ring, to the athlete's
  // colour model.
  void LearnAppearance(const cv::Mat& bgr, const Evidence& evidence);
  // log P(colour | athlete) - log P(colour | cast shadow) of a BGR pixel.
  float AppearanceLogRatio(const uint8_t* bgr) const;

  Options options_;
  BackgroundModel background_;
  cv::Mat background_grey_small_;  // for the phase correlation
  cv::Mat frame_grey_small_;
  cv::Mat frame_grey_small_8u_;
  cv::Mat window_;
  cv::Mat strong_;      // CV_8UC1 seeds
  cv::Mat weak_;        // CV_8UC1 candidates
  cv::Mat shadow_;      // CV_8UC1 pixels that differ but passed the shadow test
  cv::Mat labels_;      // CV_32SC1
  cv::Mat stats_;
  cv::Mat previous_;    // previous silhouette
  cv::Mat inverse_;     // complement of the silhouette
  cv::Mat background_intensity_;  // CV_32FC1, (B + G + R) / 3 / 255 of the background
  cv::Mat holes_;       // CV_8UC1, hole filling (and the refinement's scratch)
  cv::Mat core_;        // CV_8UC1, the silhouette eroded (RefineOutline)
  cv::Mat contrast_;    // CV_32FC1, squared colour difference from the background, noise units
  cv::Mat columns_;     // CV_32FC1, squared distances along columns (Distances)
  std::vector<float> line_;        // one column of the mask (Distances)
  std::vector<int> envelope_v_;    // lower envelope of parabolas: their apexes
  std::vector<float> envelope_z_;  // ... and the boundaries between them
  cv::Mat inverse_variance_;       // CV_32FC3, 1 / sigma^2 of the background
  std::vector<int> label_parent_;  // Label(): provisional labels' union-find
  std::vector<int> label_final_;   // ... and their final labels
  cv::Mat planes_[3];              // the frame's B, G and R planes
  cv::Mat float_planes_[3];        // ... as CV_32FC1
  cv::Mat mean_planes_[3];         // the background's mean, per plane
  cv::Mat inverse_variance_planes_[3];  // ... and 1 / sigma^2
  std::vector<float> row_levels_;  // one row's squared difference in levels
  std::vector<float> sigmoid_;     // the soft foreground's logistic, tabulated
  int weak_count_ = 0;             // pixels over weak_sigmas this frame
  float gain_ = 1.0f;   // this frame's brightness compensation
  cv::Mat grad_x_;
  cv::Mat grad_y_;
  std::vector<float> ratios_;
  std::vector<int> keep_;
  std::vector<int> candidates_;       // SelectAthlete(): seeded regions, largest first
  std::vector<int> candidate_group_;  // ... the group of each
  std::vector<cv::Rect> group_box_;   // ... and per group: its box, area and overlap
  std::vector<int> group_area_;       //     with the previous silhouette
  std::vector<int> group_overlap_;
  std::vector<int> group_keep_;       // ... 1 for the athlete's groups
  std::vector<float> athlete_colours_;  // colour histograms (kColourBins^3, BGR) of the athlete
  std::vector<float> shadow_colours_;   // ... and of the cast shadows, over the clip so far
  float athlete_samples_ = 0;           // pixels in each
  float shadow_samples_ = 0;
  std::vector<float> piece_evidence_;   // SelectAthlete(): per shadow piece, summed log ratio
  bool has_previous_ = false;
  int previous_area_ = 0;  // pixels of the remembered silhouette
  cv::Rect previous_box_;  // ... and its box
  int frames_unseen_ = 0;  // frames since the last non-empty silhouette
};

// Puts a given silhouette (CV_8UC1, > 127 = athlete, the evidence's size
// when it has one) into `evidence` with what follows from it alone: both
// distance transforms, the box, no_person, people, several_people and
// cut_by_border. Leaves the gradient and colour images as they are (empty
// ones become zero images). For diagnostics with true masks and for tests;
// allocates.
void ReplaceSilhouette(const cv::Mat& silhouette, Evidence* evidence);

}  // namespace takeoff::vision
