#include "takeoff/vision/evidence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <string>

#include "takeoff/core/error.h"

namespace takeoff::vision {
namespace {

constexpr int kSmallWidth = 160;  // width of the images the camera shift is estimated on
constexpr int kRatioStep = 4;     // brightness ratio sampled on every 4th row and column
constexpr int kRefineRadius = 3;  // window of the outline refinement: (2 r + 1)^2 pixels
constexpr int kCoreDepth = 2;     // erosions that leave the silhouette's core
constexpr int kRefinePasses = 2;
constexpr int kMaxGrowth = 4;      // a followed athlete grows at most 4 times from one frame to the next
constexpr int kFollowFrames = 15;  // frames without a silhouette through which the last one is followed
constexpr float kSigmoidRange = 15.0f;  // the soft foreground saturates beyond +-15
constexpr int kSigmoidSteps = 40;       // table entries per unit  // a halo two pixels wide takes two passes
constexpr int kColourShift = 4;         // colour models: 16 bins per channel
constexpr int kColourBins = 256 >> kColourShift;
constexpr float kColourFloor = 1e-4f;   // probability floor of a bin (about 1 / 4096 / 2.4)
constexpr float kAthleteDepth = 1.0f;   // athlete colours from pixels inside the outline ring
constexpr float kMaxColourEvidence = 2.0f;  // a pixel's colour log ratio is clamped to +-2 (a
                                            // piece enclosed by the athlete stays athlete)

int ColourBin(const uint8_t* bgr) {
  return ((bgr[0] >> kColourShift) * kColourBins + (bgr[1] >> kColourShift)) * kColourBins +
         (bgr[2] >> kColourShift);
}

std::string SizeText(const cv::Size& size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

// Allocates `m` only when its size or type differ (then once per size).
void Ensure(cv::Mat* m, cv::Size size, int type) {
  if (m->size() != size || m->type() != type) m->create(size, type);
}


// The lower envelope of the parabolas (q - v)^2 + f[v] over the v whose f is
// finite, evaluated at q = 0 .. n - 1 into d (Felzenszwalb and Huttenlocher,
// "Distance transforms of sampled functions", 2012). `v` and `z` hold n and
// n + 1 entries; d[q] is infinite when no f is.
void LowerEnvelope(const float* f, int stride_f, int n, float* d, int stride_d, int* v, float* z) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const float fq = f[q * stride_f];
    if (fq == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    float s = 0.0f;
    while (true) {
      const int p = v[k];
      s = ((fq + static_cast<float>(q) * q) - (f[p * stride_f] + static_cast<float>(p) * p)) /
          (2.0f * static_cast<float>(q - p));
      if (s > z[k]) break;
      --k;  // z[0] is -inf: k stays >= 0
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) d[q * stride_d] = kInf;
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < static_cast<float>(q)) ++k;
    const float dq = static_cast<float>(q - v[k]);
    d[q * stride_d] = dq * dq + f[v[k] * stride_f];
  }
}

// One row of Colour(): hue, saturation and intensity of the B, G, R planes.
// Branch-free (selects), a loop of its own so that the compiler vectorises it.
void ColourRow(const float* __restrict pb, const float* __restrict pg, const float* __restrict pr,
               int cols, float* __restrict h, float* __restrict s, float* __restrict i) {
  constexpr float kSixth = 2.0f * std::numbers::pi_v<float> / 6.0f;
  for (int x = 0; x < cols; ++x) {
    const float b = pb[x], g = pg[x], r = pr[x];
    const float sum = b + g + r;
    const float hi_gr = g > r ? g : r, lo_gr = g < r ? g : r;
    const float hi = b > hi_gr ? b : hi_gr;
    const float lo = b < lo_gr ? b : lo_gr;
    const float range = hi - lo;
    i[x] = sum * (1.0f / (3.0f * 255.0f));
    // Divisions outside the selects, so that the loop has no branches.
    const float saturation = 1.0f - 3.0f * lo / (sum > 1.0f ? sum : 1.0f);
    s[x] = sum > 0.0f ? saturation : 0.0f;
    const float inverse_range = 1.0f / (range > 1.0f ? range : 1.0f);
    const float per_range = range > 0.0f ? inverse_range : 0.0f;  // greys: hue 0
    float hue_r = (g - b) * per_range;
    hue_r = hue_r < 0.0f ? hue_r + 6.0f : hue_r;
    const float hue_g = (b - r) * per_range + 2.0f;
    const float hue_b = (r - g) * per_range + 4.0f;
    const float hue_gb = hi == g ? hue_g : hue_b;
    h[x] = (hi == r ? hue_r : hue_gb) * kSixth;
  }
}

// One row of ForegroundScores(): the squared difference from the background
// in noise units (`contrast`) and in levels.
void ContrastRow(const float* __restrict vb, const float* __restrict vg,
                 const float* __restrict vr, const float* __restrict mb,
                 const float* __restrict mg, const float* __restrict mr,
                 const float* __restrict wb, const float* __restrict wg,
                 const float* __restrict wr, float gain, int cols, float* __restrict contrast,
                 float* __restrict levels) {
  for (int x = 0; x < cols; ++x) {
    const float db = vb[x] - gain * mb[x];
    const float dg = vg[x] - gain * mg[x];
    const float dr = vr[x] - gain * mr[x];
    contrast[x] = db * db * wb[x] + dg * dg * wg[x] + dr * dr * wr[x];
    levels[x] = db * db + dg * dg + dr * dr;
  }
}

// Sets every element of a CV_32FC1 image (cv::Mat::setTo allocates).
void Fill(cv::Mat* image, float value) {
  for (int y = 0; y < image->rows; ++y) {
    float* row = image->ptr<float>(y);
    std::fill(row, row + image->cols, value);
  }
}

// Union-find root of provisional label `l`, halving the path on the way.
int Root(std::vector<int>& parent, int l) {
  while (parent[static_cast<size_t>(l)] != l) {
    parent[static_cast<size_t>(l)] = parent[static_cast<size_t>(parent[static_cast<size_t>(l)])];
    l = parent[static_cast<size_t>(l)];
  }
  return l;
}

}  // namespace

int EvidenceExtractor::Label(const cv::Mat& mask, int connectivity, cv::Mat* labels) {
  // Two passes: provisional labels with their equivalences (union-find),
  // then consecutive final labels and the statistics. Everything lives in
  // buffers sized for the worst case once, so labelling allocates nothing.
  std::vector<int>& parent = label_parent_;
  parent.clear();
  parent.push_back(0);
  for (int y = 0; y < mask.rows; ++y) {
    const uint8_t* in = mask.ptr<uint8_t>(y);
    int* out = labels->ptr<int>(y);
    const int* up = y > 0 ? labels->ptr<int>(y - 1) : nullptr;
    for (int x = 0; x < mask.cols; ++x) {
      if (in[x] == 0) {
        out[x] = 0;
        continue;
      }
      int label = x > 0 ? out[x - 1] : 0;
      auto join = [&](int other) {
        if (other == 0) return;
        if (label == 0) {
          label = other;
          return;
        }
        const int a = Root(parent, label), b = Root(parent, other);
        if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
      };
      if (up != nullptr) {
        join(up[x]);
        if (connectivity == 8) {
          if (x > 0) join(up[x - 1]);
          if (x + 1 < mask.cols) join(up[x + 1]);
        }
      }
      if (label == 0) {
        label = static_cast<int>(parent.size());
        parent.push_back(label);
      }
      out[x] = label;
    }
  }
  std::vector<int>& final_label = label_final_;
  final_label.assign(parent.size(), 0);
  int count = 1;
  for (size_t l = 1; l < parent.size(); ++l) {
    const int root = Root(parent, static_cast<int>(l));
    if (root == static_cast<int>(l)) final_label[l] = count++;
  }
  for (size_t l = 1; l < parent.size(); ++l) {
    final_label[l] = final_label[static_cast<size_t>(Root(parent, static_cast<int>(l)))];
  }
  for (int l = 0; l < count; ++l) {
    int* row = stats_.ptr<int>(l);
    row[cv::CC_STAT_LEFT] = mask.cols;
    row[cv::CC_STAT_TOP] = mask.rows;
    row[cv::CC_STAT_WIDTH] = -1;  // the right column until the end
    row[cv::CC_STAT_HEIGHT] = -1;  // the bottom row until the end
    row[cv::CC_STAT_AREA] = 0;
  }
  for (int y = 0; y < mask.rows; ++y) {
    int* out = labels->ptr<int>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (out[x] == 0) continue;
      const int l = final_label[static_cast<size_t>(out[x])];
      out[x] = l;
      int* row = stats_.ptr<int>(l);
      row[cv::CC_STAT_LEFT] = std::min(row[cv::CC_STAT_LEFT], x);
      row[cv::CC_STAT_TOP] = std::min(row[cv::CC_STAT_TOP], y);
      row[cv::CC_STAT_WIDTH] = std::max(row[cv::CC_STAT_WIDTH], x);
      row[cv::CC_STAT_HEIGHT] = std::max(row[cv::CC_STAT_HEIGHT], y);
      ++row[cv::CC_STAT_AREA];
    }
  }
  for (int l = 1; l < count; ++l) {
    int* row = stats_.ptr<int>(l);
    row[cv::CC_STAT_WIDTH] = row[cv::CC_STAT_WIDTH] - row[cv::CC_STAT_LEFT] + 1;
    row[cv::CC_STAT_HEIGHT] = row[cv::CC_STAT_HEIGHT] - row[cv::CC_STAT_TOP] + 1;
  }
  return count;
}

namespace {

}  // namespace

void EvidenceOptions::Check() const {
  CheckOption(min_seed_contrast >= 0.0f, "min_seed_contrast", min_seed_contrast,
              "min_seed_contrast >= 0");
  CheckOption(weak_sigmas > 0.0f, "weak_sigmas", weak_sigmas, "weak_sigmas > 0");
  CheckOption(min_weak_contrast >= 0.0f, "min_weak_contrast", min_weak_contrast,
              "min_weak_contrast >= 0");
  CheckOption(strong_sigmas > weak_sigmas, "strong_sigmas", strong_sigmas,
              "strong_sigmas > weak_sigmas");
  CheckOption(shadow_min_ratio > 0.0f && shadow_min_ratio < 1.0f, "shadow_min_ratio",
              shadow_min_ratio, "0 < shadow_min_ratio < 1");
  CheckOption(shadow_max_ratio > shadow_min_ratio && shadow_max_ratio <= 1.0f, "shadow_max_ratio",
              shadow_max_ratio, "shadow_min_ratio < shadow_max_ratio <= 1");
  CheckOption(shadow_chroma_sigmas > 0.0f, "shadow_chroma_sigmas", shadow_chroma_sigmas,
              "shadow_chroma_sigmas > 0");
  CheckOption(min_region_fraction >= 0.0f && min_region_fraction < 1.0f, "min_region_fraction",
              min_region_fraction, "0 <= min_region_fraction < 1");
  CheckOption(person_fraction > 0.0f && person_fraction <= 1.0f, "person_fraction",
              person_fraction, "0 < person_fraction <= 1");
  CheckOption(person_relative > 0.0f && person_relative <= 1.0f, "person_relative",
              person_relative, "0 < person_relative <= 1");
  CheckOption(max_hole_fraction >= 0.0f && max_hole_fraction <= 1.0f, "max_hole_fraction",
              max_hole_fraction, "0 <= max_hole_fraction <= 1");
  CheckOption(shadow_piece_share > 0.0f && shadow_piece_share <= 1.0f, "shadow_piece_share",
              shadow_piece_share, "0 < shadow_piece_share <= 1");
  CheckOption(appearance_min_samples >= 0.0f, "appearance_min_samples", appearance_min_samples,
              "appearance_min_samples >= 0");
  CheckOption(outline_chroma_weight >= 0.0f && outline_chroma_weight <= 1.0f,
              "outline_chroma_weight", outline_chroma_weight, "0 <= outline_chroma_weight <= 1");
  CheckOption(fragment_margin >= 0.0f, "fragment_margin", fragment_margin, "fragment_margin >= 0");
  CheckOption(max_camera_shift_px > 0.0f, "max_camera_shift_px", max_camera_shift_px,
              "max_camera_shift_px > 0");
  CheckOption(min_changed_fraction >= 0.0f && min_changed_fraction <= 1.0f,
              "min_changed_fraction", min_changed_fraction, "0 <= min_changed_fraction <= 1");
  CheckOption(max_brightness_change > 0.0f, "max_brightness_change", max_brightness_change,
              "max_brightness_change > 0");
  CheckOption(update_rate >= 0.0f && update_rate < 1.0f, "update_rate", update_rate,
              "0 <= update_rate < 1");
}

EvidenceExtractor::EvidenceExtractor(const BackgroundModel& background, const Options& options)
    : options_(options), background_(background.mean().clone(), background.sigma().clone()) {
  options_.Check();
  if (background_.empty()) throw UsageError("EvidenceExtractor: the background model is empty");
  const cv::Size size = background_.size();
  cv::Mat grey;
  cv::transform(background_.mean(), grey, cv::Matx13f(1.0f, 1.0f, 1.0f) * (1.0f / (3.0f * 255.0f)));
  background_intensity_ = grey;
  const int small_width = std::min(kSmallWidth, size.width);
  const int small_height = std::max(8, size.height * small_width / size.width);
  cv::resize(background_intensity_, background_grey_small_, cv::Size(small_width, small_height), 0,
             0, cv::INTER_AREA);
  cv::createHanningWindow(window_, background_grey_small_.size(), CV_32F);
  UpdateInverseVariance();
  const int entries = static_cast<int>(2 * kSigmoidRange * kSigmoidSteps) + 1;
  sigmoid_.resize(static_cast<size_t>(entries));
  for (int i = 0; i < entries; ++i) {
    const double t = static_cast<double>(i) / kSigmoidSteps - kSigmoidRange;
    sigmoid_[static_cast<size_t>(i)] = static_cast<float>(1.0 / (1.0 + std::exp(-t)));
  }
  ratios_.reserve(static_cast<size_t>((size.width / kRatioStep + 1) * (size.height / kRatioStep + 1)));
  for (std::vector<int>* v :
       {&candidates_, &candidate_group_, &group_area_, &group_overlap_, &group_keep_}) {
    v->reserve(256);
  }
  group_box_.reserve(256);
  const size_t bins = static_cast<size_t>(kColourBins) * kColourBins * kColourBins;
  athlete_colours_.assign(bins, 0.0f);
  shadow_colours_.assign(bins, 0.0f);
  piece_evidence_.reserve(static_cast<size_t>(size.area()) / 2 + 2);
}

void EvidenceExtractor::Reset() {
  has_previous_ = false;
  previous_area_ = 0;
  frames_unseen_ = 0;
  std::fill(athlete_colours_.begin(), athlete_colours_.end(), 0.0f);
  std::fill(shadow_colours_.begin(), shadow_colours_.end(), 0.0f);
  athlete_samples_ = 0;
  shadow_samples_ = 0;
}

float EvidenceExtractor::AppearanceLogRatio(const uint8_t* bgr) const {
  const size_t bin = static_cast<size_t>(ColourBin(bgr));
  const float athlete = athlete_colours_[bin] / athlete_samples_ + kColourFloor;
  const float shadow = shadow_colours_[bin] / shadow_samples_ + kColourFloor;
  return std::clamp(std::log(athlete / shadow), -kMaxColourEvidence, kMaxColourEvidence);
}

void EvidenceExtractor::LearnAppearance(const cv::Mat& bgr, const Evidence& evidence) {
  // The athlete's colours: the silhouette inside its outline ring (the
  // outline's pixels are mixed with the background), reclaimed dark clothing
  // included. (Without the pixels that passed the shadow test, dark shorts
  // were never athlete colours and the model rejected them: 04 0.784 ->
  // 0.768.) The shadows' colours are learned in SelectAthlete().
  const cv::Rect box = evidence.status.athlete_box;
  if (box.area() == 0) return;
  const int margin = std::max(box.width, box.height) / 4;
  const cv::Rect roi = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin,
                                box.height + 2 * margin) &
                       cv::Rect(0, 0, bgr.cols, bgr.rows);
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    const uint8_t* in = bgr.ptr<uint8_t>(y);
    const float* inside = evidence.distance_inside.ptr<float>(y);
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      if (inside[x] > kAthleteDepth) {
        athlete_colours_[static_cast<size_t>(ColourBin(in + 3 * x))] += 1.0f;
        athlete_samples_ += 1.0f;
      }
    }
  }
}

void EvidenceExtractor::UpdateInverseVariance() {
  cv::multiply(background_.sigma(), background_.sigma(), inverse_variance_);
  cv::divide(1.0, inverse_variance_, inverse_variance_);
  cv::split(inverse_variance_, inverse_variance_planes_);
  cv::split(background_.mean(), mean_planes_);
}

void EvidenceExtractor::Colour(const cv::Mat& bgr, Evidence* evidence) {
  // Over float planes, row by row (ColourRow vectorises).
  cv::split(bgr, planes_);
  for (int c = 0; c < 3; ++c) planes_[c].convertTo(float_planes_[c], CV_32F);
  for (int y = 0; y < bgr.rows; ++y) {
    const float* __restrict pb = float_planes_[0].ptr<float>(y);
    const float* __restrict pg = float_planes_[1].ptr<float>(y);
    const float* __restrict pr = float_planes_[2].ptr<float>(y);
    float* __restrict h = evidence->hue.ptr<float>(y);
    float* __restrict s = evidence->saturation.ptr<float>(y);
    float* __restrict i = evidence->intensity.ptr<float>(y);
    ColourRow(pb, pg, pr, bgr.cols, h, s, i);
  }
}

void EvidenceExtractor::ForegroundScores(float gain, Evidence* evidence) {
  // Works on the planes (Colour() split the frame): a first loop without
  // branches over a row (vectorised) gives the squared difference in noise
  // units and in levels; a second applies the shadow test where the first
  // found a difference, and the thresholds.
  const float weak2 = options_.weak_sigmas * options_.weak_sigmas;
  const float strong2 = options_.strong_sigmas * options_.strong_sigmas;
  const float chroma2 = options_.shadow_chroma_sigmas * options_.shadow_chroma_sigmas;
  const float lo = options_.shadow_min_ratio, hi = options_.shadow_max_ratio;
  const float seed2 = options_.min_seed_contrast * options_.min_seed_contrast;
  const float weak_levels2 = options_.min_weak_contrast * options_.min_weak_contrast;
  const int cols = strong_.cols;
  float* __restrict levels = row_levels_.data();
  int weak_count = 0;
  for (int y = 0; y < strong_.rows; ++y) {
    const float* __restrict vb = float_planes_[0].ptr<float>(y);
    const float* __restrict vg = float_planes_[1].ptr<float>(y);
    const float* __restrict vr = float_planes_[2].ptr<float>(y);
    const float* __restrict mb = mean_planes_[0].ptr<float>(y);
    const float* __restrict mg = mean_planes_[1].ptr<float>(y);
    const float* __restrict mr = mean_planes_[2].ptr<float>(y);
    const float* __restrict wb = inverse_variance_planes_[0].ptr<float>(y);
    const float* __restrict wg = inverse_variance_planes_[1].ptr<float>(y);
    const float* __restrict wr = inverse_variance_planes_[2].ptr<float>(y);
    float* __restrict contrast = contrast_.ptr<float>(y);
    ContrastRow(vb, vg, vr, mb, mg, mr, wb, wg, wr, gain, cols, contrast, levels);
    float* prob = evidence->foreground.ptr<float>(y);
    uint8_t* strong = strong_.ptr<uint8_t>(y);
    uint8_t* weak = weak_.ptr<uint8_t>(y);
    uint8_t* shadow = shadow_.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) {
      float d2 = contrast[x];
      if (d2 > weak2) {
        // Shadow: darker by a ratio in [lo, hi] with the background's
        // colour, frame = a * background to within the noise (two degrees of
        // freedom left). An extra grey offset (frame = a * bg + b) leaves
        // one, and then any darker, similar-hued clothing passes as shadow:
        // on the dev set it cost more than having no shadow test at all.
        const float v[3] = {vb[x], vg[x], vr[x]};
        const float m[3] = {gain * mb[x], gain * mg[x], gain * mr[x]};
        const float w[3] = {wb[x], wg[x], wr[x]};
        const float sum_v = v[0] + v[1] + v[2], sum_m = m[0] + m[1] + m[2];
        const float ratio = sum_m > 0.0f ? sum_v / sum_m : 0.0f;
        if (ratio >= lo && ratio <= hi) {
          const float sbb = w[0] * m[0] * m[0] + w[1] * m[1] * m[1] + w[2] * m[2] * m[2];
          const float sib = w[0] * v[0] * m[0] + w[1] * v[1] * m[1] + w[2] * v[2] * m[2];
          const float a = sbb > 1e-6f ? sib / sbb : 0.0f;
          float r2 = 0.0f;
          for (int c = 0; c < 3; ++c) {
            const float d = v[c] - a * m[c];
            r2 += d * d * w[c];
          }
          if (a > 0.0f && r2 < chroma2) d2 = r2;
        }
      }
      shadow[x] = contrast[x] > weak2 && d2 <= weak2 && levels[x] > weak_levels2 ? 255 : 0;
      // Background: chi-square with 3 degrees of freedom; the foreground is
      // flat in colour, with the prior folded into weak_sigmas (p = 0.5 there).
      const float t = 0.5f * (d2 - weak2);
      prob[x] = t >= kSigmoidRange
                    ? 1.0f
                    : (t <= -kSigmoidRange
                           ? 0.0f
                           : sigmoid_[static_cast<int>((t + kSigmoidRange) * kSigmoidSteps + 0.5f)]);
      const bool is_weak = d2 > weak2 && levels[x] > weak_levels2;
      weak[x] = is_weak ? 255 : 0;
      weak_count += is_weak ? 1 : 0;
      strong[x] = d2 > strong2 && levels[x] > seed2 ? 255 : 0;
    }
  }
  weak_count_ = weak_count;
}

void EvidenceExtractor::RefineOutline(const cv::Mat& bgr, const cv::Rect& box, cv::Mat* silhouette) {
  const int r = kRefineRadius;
  const cv::Rect all(0, 0, bgr.cols, bgr.rows);
  const cv::Rect roi = cv::Rect(box.x - r - 1, box.y - r - 1, box.width + 2 * r + 2,
                                box.height + 2 * r + 2) & all;
  // Core: the silhouette eroded kCoreDepth times; the band is the rest.
  // (kCoreDepth erosions by 3x3 = all of the (2 kCoreDepth + 1)^2 window is
  // silhouette: a minimum along rows, then along columns; off the image is not.)
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    const uint8_t* in = silhouette->ptr<uint8_t>(y);
    uint8_t* out = holes_.ptr<uint8_t>(y);
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      uint8_t m = 255;
      for (int dx = -kCoreDepth; dx <= kCoreDepth; ++dx) {
        const int xx = x + dx;
        m = std::min<uint8_t>(m, xx < 0 || xx >= bgr.cols ? 0 : in[xx]);
      }
      out[x] = m;
    }
  }
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    uint8_t* out = core_.ptr<uint8_t>(y);
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      uint8_t m = 255;
      for (int dy = -kCoreDepth; dy <= kCoreDepth; ++dy) {
        const int yy = y + dy;
        m = std::min<uint8_t>(m, yy < roi.y || yy >= roi.y + roi.height ? 0 : holes_.ptr<uint8_t>(yy)[x]);
      }
      out[x] = m;
    }
  }
  const float gain = gain_;
  for (int y = box.y; y < box.y + box.height; ++y) {
    uint8_t* out = silhouette->ptr<uint8_t>(y);
    const uint8_t* core = core_.ptr<uint8_t>(y);
    const uint8_t* in = bgr.ptr<uint8_t>(y);
    const float* mean = background_.mean().ptr<float>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (out[x] == 0 || core[x] != 0) continue;
      if (options_.peel_outline) {
        // Only the outer ring: a pixel with a 4-neighbour off the silhouette
        // (or off the image). Mixed pixels lie at the outline; a pixel
        // deeper in whose colour the nearby core lacks (a thin or textured
        // limb judged against one fallback colour) is the athlete's.
        const uint8_t* up = y > 0 ? silhouette->ptr<uint8_t>(y - 1) : nullptr;
        const uint8_t* down = y + 1 < bgr.rows ? silhouette->ptr<uint8_t>(y + 1) : nullptr;
        const bool outer = x == 0 || x + 1 == bgr.cols || up == nullptr || down == nullptr ||
                           out[x - 1] == 0 || out[x + 1] == 0 || up[x] == 0 || down[x] == 0;
        if (!outer) continue;
      }
      const int b = in[3 * x], g = in[3 * x + 1], rr = in[3 * x + 2];
      // Colour distances with the chroma weighed against the luma (whose
      // 3 Y^2 is the squared distance of a grey step of Y levels).
      const float w = options_.outline_chroma_weight, wy = 3.0f * (1.0f - w);
      auto distance = [w, wy](float db, float dg, float dr) {
        const float luma = 0.114f * db + 0.587f * dg + 0.299f * dr;
        return w * (db * db + dg * dg + dr * dr) + wy * luma * luma;
      };
      const float to_background = distance(b - gain * mean[3 * x], g - gain * mean[3 * x + 1],
                                           rr - gain * mean[3 * x + 2]);
      // The nearest core colour in the window; without core (a thin limb),
      // the most contrasted silhouette pixel of the window.
      float to_athlete = std::numeric_limits<float>::max();
      float best_contrast = -1.0f;
      float fallback = std::numeric_limits<float>::max();
      for (int yy = std::max(0, y - r); yy <= std::min(bgr.rows - 1, y + r); ++yy) {
        const uint8_t* s = silhouette->ptr<uint8_t>(yy);
        const uint8_t* k = core_.ptr<uint8_t>(yy);
        const uint8_t* q = bgr.ptr<uint8_t>(yy);
        const float* contrast = contrast_.ptr<float>(yy);
        for (int xx = std::max(0, x - r); xx <= std::min(bgr.cols - 1, x + r); ++xx) {
          if (s[xx] == 0) continue;
          const float d2 = distance(q[3 * xx] - b, q[3 * xx + 1] - g, q[3 * xx + 2] - rr);
          if (k[xx] != 0) {
            to_athlete = std::min(to_athlete, d2);
          } else if (contrast[xx] > best_contrast) {
            best_contrast = contrast[xx];
            fallback = d2;
          }
        }
      }
      if (to_athlete == std::numeric_limits<float>::max()) to_athlete = fallback;
      // Marked 1 (still "in" for the neighbours' tests), cleared below.
      if (to_athlete > to_background) out[x] = 1;
    }
  }
  for (int y = box.y; y < box.y + box.height; ++y) {
    uint8_t* out = silhouette->ptr<uint8_t>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (out[x] == 1) out[x] = 0;
    }
  }
}

void EvidenceExtractor::SelectAthlete(const cv::Mat& bgr, Evidence* evidence) {
  FrameStatus& status = evidence->status;
  const int rows = weak_.rows, cols = weak_.cols;
  const double pixels = static_cast<double>(rows) * cols;
  const int count =
      Label(weak_, 8, &labels_);
  // keep_ holds, per label: [has strong seed, overlap with the previous silhouette].
  keep_.assign(static_cast<size_t>(2 * count), 0);
  for (int y = 0; y < rows; ++y) {
    const int* lab = labels_.ptr<int>(y);
    const uint8_t* strong = strong_.ptr<uint8_t>(y);
    const uint8_t* prev = has_previous_ ? previous_.ptr<uint8_t>(y) : nullptr;
    for (int x = 0; x < cols; ++x) {
      if (lab[x] == 0) continue;
      if (strong[x] != 0) keep_[2 * lab[x]] = 1;
      if (prev != nullptr && prev[x] != 0) ++keep_[2 * lab[x] + 1];
    }
  }
  const int min_area = static_cast<int>(std::ceil(options_.min_region_fraction * pixels));
  const double person_pixels = options_.person_fraction * pixels;
  auto region_box = [&](int l) {
    return cv::Rect(stats_.at<int>(l, cv::CC_STAT_LEFT), stats_.at<int>(l, cv::CC_STAT_TOP),
                    stats_.at<int>(l, cv::CC_STAT_WIDTH), stats_.at<int>(l, cv::CC_STAT_HEIGHT));
  };
  // Candidates: seeded regions of at least min_area, largest first.
  candidates_.clear();
  for (int l = 1; l < count; ++l) {
    if (keep_[2 * l] == 0 || stats_.at<int>(l, cv::CC_STAT_AREA) < min_area) {
      keep_[2 * l] = 0;
      continue;
    }
    candidates_.push_back(l);
  }
  std::sort(candidates_.begin(), candidates_.end(), [&](int a, int b) {
    const int area_a = stats_.at<int>(a, cv::CC_STAT_AREA), area_b = stats_.at<int>(b, cv::CC_STAT_AREA);
    return area_a != area_b ? area_a > area_b : a < b;
  });
  // Groups: a person whose clothing matches the background in places falls
  // apart into pieces (arms, legs, head), none of them person-sized. Each
  // region starts a group unless an earlier (larger) group took it; a group
  // takes the pieces smaller than a person whose boxes come within
  // fragment_margin of its own box size, growing as it takes them. Two
  // person-sized regions are never grouped (two people side by side).
  const int num_candidates = static_cast<int>(candidates_.size());
  candidate_group_.assign(static_cast<size_t>(num_candidates), -1);
  group_box_.clear();
  group_area_.clear();
  group_overlap_.clear();
  for (int i = 0; i < num_candidates; ++i) {
    if (candidate_group_[static_cast<size_t>(i)] >= 0) continue;
    const int g = static_cast<int>(group_box_.size());
    const int first = candidates_[static_cast<size_t>(i)];
    candidate_group_[static_cast<size_t>(i)] = g;
    const cv::Rect first_box = region_box(first);
    const bool leader_is_person = stats_.at<int>(first, cv::CC_STAT_AREA) >= person_pixels;
    cv::Rect box = first_box;
    int group_area = stats_.at<int>(first, cv::CC_STAT_AREA);
    int overlap = keep_[2 * first + 1];
    for (bool grew = true; grew;) {
      grew = false;
      // A person takes the pieces near its own box; a group of pieces grows.
      const cv::Rect base = leader_is_person ? first_box : box;
      const int margin = static_cast<int>(options_.fragment_margin * std::max(base.width, base.height));
      const cv::Rect grown(base.x - margin, base.y - margin, base.width + 2 * margin,
                           base.height + 2 * margin);
      for (int j = i + 1; j < num_candidates; ++j) {
        if (candidate_group_[static_cast<size_t>(j)] >= 0) continue;
        const int l = candidates_[static_cast<size_t>(j)];
        if (stats_.at<int>(l, cv::CC_STAT_AREA) >= person_pixels) continue;
        const cv::Rect r = region_box(l);
        if ((r & grown).area() == 0) continue;
        candidate_group_[static_cast<size_t>(j)] = g;
        box |= r;
        group_area += stats_.at<int>(l, cv::CC_STAT_AREA);
        overlap += keep_[2 * l + 1];
        grew = !leader_is_person;
      }
    }
    group_box_.push_back(box);
    group_area_.push_back(group_area);
    group_overlap_.push_back(overlap);
  }
  const int num_groups = static_cast<int>(group_box_.size());
  int largest = -1, largest_area = 0, best_overlap = 0, tracked = -1;
  for (int g = 0; g < num_groups; ++g) {
    if (group_area_[static_cast<size_t>(g)] > largest_area) {
      largest_area = group_area_[static_cast<size_t>(g)];
      largest = g;
    }
    // A region many times the athlete's last area that covers it is not
    // the athlete (the exposure changed behind them): it is not followed.
    const bool burst = has_previous_ && group_area_[static_cast<size_t>(g)] > kMaxGrowth * previous_area_;
    if (!burst && group_overlap_[static_cast<size_t>(g)] > best_overlap) {
      best_overlap = group_overlap_[static_cast<size_t>(g)];
      tracked = g;
    }
  }
  const double person_area =
      std::max(person_pixels, static_cast<double>(options_.person_relative) * largest_area);
  status.people = 0;
  for (int g = 0; g < num_groups; ++g) {
    if (group_area_[static_cast<size_t>(g)] >= person_area) ++status.people;
  }
  // The athlete followed from the previous frames. When the group that
  // overlaps the previous silhouette most is person-sized, that group alone
  // is the athlete. Otherwise the athlete has come apart (a torso that
  // matches the background leaves arms and legs, fast rotation leaves little
  // overlap, a person who moved further than their size): every group
  // whose box meets the previous box grown by a quarter of its size, while
  // together they keep a third of the previous area. A group more than kMaxGrowth times the previous area is never
  // followed (an exposure change behind the athlete).
  group_keep_.assign(static_cast<size_t>(num_groups), 0);
  int follow_area = 0;
  if (has_previous_) {
    const int margin = std::max(previous_box_.width, previous_box_.height) / 4;
    const cv::Rect near(previous_box_.x - margin, previous_box_.y - margin,
                        previous_box_.width + 2 * margin, previous_box_.height + 2 * margin);
    for (int g = 0; g < num_groups; ++g) {
      const int group_area = group_area_[static_cast<size_t>(g)];
      if (group_area <= kMaxGrowth * previous_area_ &&
          (group_box_[static_cast<size_t>(g)] & near).area() > 0) {
        group_keep_[static_cast<size_t>(g)] = 1;
        follow_area += group_area;
      }
    }
  }
  const bool tracked_is_person =
      tracked >= 0 && group_area_[static_cast<size_t>(tracked)] >= person_area;
  const bool follows = tracked_is_person || (has_previous_ && follow_area > 0 && 3 * follow_area >= previous_area_);
  int athlete = -1;
  if (tracked_is_person) {
    athlete = tracked;
    std::fill(group_keep_.begin(), group_keep_.end(), 0);
    group_keep_[static_cast<size_t>(tracked)] = 1;
  } else if (follows) {
    for (int g = 0; g < num_groups && athlete < 0; ++g) {
      if (group_keep_[static_cast<size_t>(g)] != 0) athlete = g;
    }
  } else {
    std::fill(group_keep_.begin(), group_keep_.end(), 0);
    // Nothing followed: the largest region, once the athlete has been lost
    // for kFollowFrames (until then no one: someone else walking by is not
    // the athlete, nor is the sky when the exposure changes).
    if (!has_previous_ && largest >= 0 && largest_area >= person_pixels) {
      athlete = largest;
      group_keep_[static_cast<size_t>(largest)] = 1;
    }
  }
  status.no_person = athlete < 0;
  status.several_people = status.people > 1;

  // The athlete's group and the fragments beside it.
  if (athlete >= 0) {
    for (int l = 1; l < count; ++l) keep_[2 * l] = 0;
    for (int i = 0; i < num_candidates; ++i) {
      if (group_keep_[static_cast<size_t>(candidate_group_[static_cast<size_t>(i)])] != 0) {
        keep_[2 * candidates_[static_cast<size_t>(i)]] = 1;
      }
    }
  } else {
    std::fill(keep_.begin(), keep_.end(), 0);
  }
  cv::Mat& silhouette = evidence->silhouette;
  int area = 0;
  int x0 = cols, y0 = rows, x1 = -1, y1 = -1;
  for (int y = 0; y < rows; ++y) {
    const int* lab = labels_.ptr<int>(y);
    uint8_t* out = silhouette.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) {
      const bool on = lab[x] != 0 && keep_[2 * lab[x]] != 0;
      out[x] = on ? 255 : 0;
      if (on) {
        ++area;
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    }
  }

  if (area > 0 && options_.reclaim_shadow_pieces) {
    // Dark clothing of the background's hue passes the shadow test, but a
    // cast shadow meets the athlete at one end only (where it touches the
    // ground), while dark shorts or trousers lie between athlete pixels. A
    // piece of "shadow" next to the athlete of whose outline at least
    // shadow_piece_share borders the athlete is athlete.
    const cv::Rect all(0, 0, cols, rows);
    const int margin = std::max(x1 - x0 + 1, y1 - y0 + 1) / 4;
    const cv::Rect roi =
        cv::Rect(x0 - margin, y0 - margin, x1 - x0 + 1 + 2 * margin, y1 - y0 + 1 + 2 * margin) & all;
    const float share = options_.shadow_piece_share;
    cv::Mat shadow_labels = labels_(roi);
    const int pieces = Label(shadow_(roi), 4, &shadow_labels);
    // keep_ per piece: [borders the athlete, borders the background].
    keep_.assign(static_cast<size_t>(2 * pieces), 0);
    // With colour models of the athlete and of the cast shadows learned
    // over the clip, a piece's colours weigh in: the log-likelihood ratio,
    // averaged over its pixels, is added to the log odds of its border.
    const bool by_colour = options_.appearance_model &&
                           athlete_samples_ >= options_.appearance_min_samples &&
                           shadow_samples_ >= options_.appearance_min_samples &&
                           athlete_samples_ > 0.0f && shadow_samples_ > 0.0f;
    piece_evidence_.assign(static_cast<size_t>(pieces), 0.0f);
    for (int y = 0; y < roi.height; ++y) {
      const int* lab = shadow_labels.ptr<int>(y);
      const uint8_t* in = bgr.ptr<uint8_t>(y + roi.y) + 3 * roi.x;
      for (int x = 0; x < roi.width; ++x) {
        const int l = lab[x];
        if (l == 0) continue;
        if (by_colour) piece_evidence_[static_cast<size_t>(l)] += AppearanceLogRatio(in + 3 * x);
        const int gx = x + roi.x, gy = y + roi.y;
        const int nx[4] = {gx - 1, gx + 1, gx, gx};
        const int ny[4] = {gy, gy, gy - 1, gy + 1};
        for (int k = 0; k < 4; ++k) {
          if (nx[k] < 0 || ny[k] < 0 || nx[k] >= cols || ny[k] >= rows) continue;
          if (shadow_.ptr<uint8_t>(ny[k])[nx[k]] != 0) continue;
          ++keep_[2 * l + (silhouette.ptr<uint8_t>(ny[k])[nx[k]] != 0 ? 0 : 1)];
        }
      }
    }
    for (int y = 0; y < roi.height; ++y) {
      const int* lab = shadow_labels.ptr<int>(y);
      uint8_t* out = silhouette.ptr<uint8_t>(y + roi.y) + roi.x;
      for (int x = 0; x < roi.width; ++x) {
        const int l = lab[x];
        if (l == 0) continue;
        const float athlete_border = static_cast<float>(keep_[2 * l]);
        const float background_border = static_cast<float>(keep_[2 * l + 1]);
        if (options_.appearance_model &&
            athlete_border < 0.5f * share * (athlete_border + background_border)) {
          // The shadows' colours: pieces that hardly border the athlete.
          // (All shadow-test pixels outside the silhouette taught it the
          // colours of dark clothing the border rule had left out, which
          // it then rejected for good: 09 0.667 -> 0.652.)
          const uint8_t* pixel = bgr.ptr<uint8_t>(y + roi.y) + 3 * (x + roi.x);
          shadow_colours_[static_cast<size_t>(ColourBin(pixel))] += 1.0f;
          shadow_samples_ += 1.0f;
        }
        if (athlete_border == 0.0f) continue;
        if (by_colour) {
          // log odds of the border against those of `share`, plus the colours'.
          const float area = static_cast<float>(stats_.at<int>(l, cv::CC_STAT_AREA));
          const float border_odds =
              std::log((athlete_border + 0.5f) / (background_border + 0.5f)) -
              std::log(share / (1.0f - share + 1e-6f));
          if (border_odds + piece_evidence_[static_cast<size_t>(l)] / area <= 0.0f) continue;
        } else if (athlete_border < share * (athlete_border + background_border)) {
          continue;
        }
        out[x] = 255;
        ++area;
        x0 = std::min(x0, x + roi.x);
        x1 = std::max(x1, x + roi.x);
        y0 = std::min(y0, y + roi.y);
        y1 = std::max(y1, y + roi.y);
      }
    }
  }

  if (area > 0 && options_.refine_outline) {
    const cv::Rect box(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
    for (int pass = 0; pass < kRefinePasses; ++pass) RefineOutline(bgr, box, &silhouette);
    // Pieces the refinement cut off without a seed of their own were
    // compression speckle joined to the athlete by its halo.
    cv::Mat piece_labels = labels_(box);
    const int pieces = Label(silhouette(box), 8, &piece_labels);
    keep_.assign(static_cast<size_t>(pieces), 0);
    for (int y = 0; y < box.height; ++y) {
      const int* lab = piece_labels.ptr<int>(y);
      const uint8_t* strong = strong_.ptr<uint8_t>(y + box.y) + box.x;
      for (int x = 0; x < box.width; ++x) {
        if (strong[x] != 0) keep_[lab[x]] = 1;
      }
    }
    for (int y = 0; y < box.height; ++y) {
      const int* lab = piece_labels.ptr<int>(y);
      uint8_t* out = silhouette.ptr<uint8_t>(y + box.y) + box.x;
      for (int x = 0; x < box.width; ++x) {
        if (keep_[lab[x]] == 0) out[x] = 0;
      }
    }
    area = 0;
    const int bx0 = x0, by0 = y0, bx1 = x1, by1 = y1;
    x0 = cols, y0 = rows, x1 = -1, y1 = -1;
    for (int y = by0; y <= by1; ++y) {
      const uint8_t* out = silhouette.ptr<uint8_t>(y);
      for (int x = bx0; x <= bx1; ++x) {
        if (out[x] == 0) continue;
        ++area;
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    }
  }

  // Fill holes: background not connected to the outside, up to a size; all
  // of them lie in the silhouette's box.
  if (area > 0 && options_.max_hole_fraction > 0.0f) {
    const cv::Rect box(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
    // Components of the non-silhouette pixels of the box (4-connected);
    // those that touch the box's edge are outside, the others are holes.
    cv::Mat holes = holes_(cv::Rect(0, 0, box.width, box.height));
    for (int y = 0; y < box.height; ++y) {
      const uint8_t* in = silhouette.ptr<uint8_t>(y + box.y) + box.x;
      uint8_t* out = holes.ptr<uint8_t>(y);
      for (int x = 0; x < box.width; ++x) out[x] = in[x] == 0 ? 255 : 0;
    }
    cv::Mat hole_labels = labels_(cv::Rect(0, 0, box.width, box.height));
    const int hole_count = Label(holes, 4, &hole_labels);
    const int max_hole = static_cast<int>(options_.max_hole_fraction * area);
    for (int l = 1; l < hole_count; ++l) {
      if (stats_.at<int>(l, cv::CC_STAT_AREA) > max_hole) continue;
      const cv::Rect r(stats_.at<int>(l, cv::CC_STAT_LEFT), stats_.at<int>(l, cv::CC_STAT_TOP),
                       stats_.at<int>(l, cv::CC_STAT_WIDTH), stats_.at<int>(l, cv::CC_STAT_HEIGHT));
      if (r.x == 0 || r.y == 0 || r.x + r.width == box.width || r.y + r.height == box.height) {
        continue;  // open to the outside
      }
      for (int y = r.y; y < r.y + r.height; ++y) {
        const int* lab = hole_labels.ptr<int>(y);
        uint8_t* out = silhouette.ptr<uint8_t>(y + box.y) + box.x;
        for (int x = r.x; x < r.x + r.width; ++x) {
          if (lab[x] == l) {
            out[x] = 255;
            ++area;
          }
        }
      }
    }
  }
  status.foreground_fraction = static_cast<float>(area / pixels);
  status.athlete_box = area > 0 ? cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) : cv::Rect();
  status.cut_by_border =
      area > 0 && (x0 == 0 || y0 == 0 || x1 == cols - 1 || y1 == rows - 1);
  // The last silhouette is remembered through up to kFollowFrames frames
  // without one, so that the athlete is followed through a brief loss.
  if (area > 0) {
    silhouette.copyTo(previous_);
    previous_area_ = area;
    previous_box_ = status.athlete_box;
    has_previous_ = true;
    frames_unseen_ = 0;
  } else if (++frames_unseen_ > kFollowFrames) {
    has_previous_ = false;
  }
}

void EvidenceExtractor::Gradients(const cv::Mat& intensity) {
  // 3x3 Sobel over 8 (so a unit step gives 1), borders reflected without
  // repeating the edge pixel (OpenCV's BORDER_REFLECT_101).
  const int rows = intensity.rows, cols = intensity.cols;
  auto reflect = [](int i, int n) { return i < 0 ? std::min(1, n - 1) : (i >= n ? std::max(n - 2, 0) : i); };
  for (int y = 0; y < rows; ++y) {
    const float* up = intensity.ptr<float>(reflect(y - 1, rows));
    const float* mid = intensity.ptr<float>(y);
    const float* down = intensity.ptr<float>(reflect(y + 1, rows));
    float* gx = grad_x_.ptr<float>(y);
    float* gy = grad_y_.ptr<float>(y);
    auto at = [&](int x, int l, int r) {
      gx[x] = 0.125f * ((up[r] - up[l]) + 2.0f * (mid[r] - mid[l]) + (down[r] - down[l]));
      gy[x] = 0.125f * ((down[l] - up[l]) + 2.0f * (down[x] - up[x]) + (down[r] - up[r]));
    };
    at(0, reflect(-1, cols), reflect(1, cols));
    for (int x = 1; x + 1 < cols; ++x) at(x, x - 1, x + 1);
    if (cols > 1) at(cols - 1, reflect(cols - 2, cols), reflect(cols, cols));
  }
}

void EvidenceExtractor::Distances(Evidence* evidence) {
  // Exact Euclidean distances, separable: squared distances along columns,
  // then the lower envelope along rows. Only the silhouette's box has
  // silhouette pixels, so columns outside it are infinite and only its
  // columns enter the row pass; inside distances are zero outside the box.
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const cv::Mat& mask = evidence->silhouette;
  const int rows = mask.rows, cols = mask.cols;
  const cv::Rect box = evidence->status.athlete_box;
  cv::Mat& outside = evidence->distance_outside;
  cv::Mat& inside = evidence->distance_inside;
  Fill(&inside, 0.0f);
  if (box.area() == 0) {
    Fill(&outside, static_cast<float>(rows + cols));
    return;
  }
  int* v = envelope_v_.data();
  float* z = envelope_z_.data();
  float* line = line_.data();
  // Outside: f = 0 on the silhouette.
  for (int x = box.x; x < box.x + box.width; ++x) {
    for (int y = 0; y < rows; ++y) line[y] = mask.ptr<uint8_t>(y)[x] != 0 ? 0.0f : kInf;
    LowerEnvelope(line, 1, rows, columns_.ptr<float>(0) + x, cols, v, z);
  }
  for (int y = 0; y < rows; ++y) {
    float* out = outside.ptr<float>(y);
    const float* g = columns_.ptr<float>(y) + box.x;
    // The envelope over the box's columns, evaluated over the whole row.
    int k = -1;
    float s = 0.0f;
    for (int q = 0; q < box.width; ++q) {
      if (g[q] == kInf) continue;
      if (k < 0) {
        k = 0;
        v[0] = q;
        z[0] = -kInf;
        z[1] = kInf;
        continue;
      }
      while (true) {
        const int p = v[k];
        s = ((g[q] + static_cast<float>(q) * q) - (g[p] + static_cast<float>(p) * p)) /
            (2.0f * static_cast<float>(q - p));
        if (s > z[k]) break;
        --k;
      }
      ++k;
      v[k] = q;
      z[k] = s;
      z[k + 1] = kInf;
    }
    if (k < 0) {  // no silhouette pixel in any column: cannot happen inside the box
      for (int x = 0; x < cols; ++x) out[x] = static_cast<float>(rows + cols);
      continue;
    }
    k = 0;
    for (int x = 0; x < cols; ++x) {
      const float q = static_cast<float>(x - box.x);
      while (z[k + 1] < q) ++k;
      const float dq = q - static_cast<float>(v[k]);
      out[x] = dq * dq + g[v[k]];
    }
    for (int x = 0; x < cols; ++x) out[x] = std::sqrt(out[x]);
  }
  // Inside: f = 0 off the silhouette, within the box grown by one pixel
  // (pixels beyond the image count as far, as in cv::distanceTransform).
  const cv::Rect roi =
      cv::Rect(box.x - 1, box.y - 1, box.width + 2, box.height + 2) & cv::Rect(0, 0, cols, rows);
  for (int x = roi.x; x < roi.x + roi.width; ++x) {
    for (int y = 0; y < roi.height; ++y) {
      line[y] = mask.ptr<uint8_t>(roi.y + y)[x] != 0 ? kInf : 0.0f;
    }
    LowerEnvelope(line, 1, roi.height, columns_.ptr<float>(roi.y) + x, cols, v, z);
  }
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    float* out = inside.ptr<float>(y) + roi.x;
    const float* g = columns_.ptr<float>(y) + roi.x;
    LowerEnvelope(g, 1, roi.width, out, 1, v, z);
    const uint8_t* in = mask.ptr<uint8_t>(y) + roi.x;
    for (int x = 0; x < roi.width; ++x) out[x] = in[x] != 0 ? std::sqrt(out[x]) : 0.0f;
  }
}

void EvidenceExtractor::EstimateCamera(const cv::Mat& bgr, Evidence* evidence) {
  // Phase correlation alone wanders on a static scene with little texture or
  // many movers; a camera that moved also changes much of the picture, so
  // the shift is only estimated (and the flag only raised) when it did.
  const double changed = static_cast<double>(weak_count_) / static_cast<double>(weak_.total());
  evidence->status.camera_shift_px = 0.0f;
  evidence->status.moving_camera = false;
  if (changed <= options_.min_changed_fraction) return;
  cv::resize(evidence->intensity, frame_grey_small_, background_grey_small_.size(), 0, 0,
             cv::INTER_AREA);
  double response = 0.0;
  const cv::Point2d shift =
      cv::phaseCorrelate(background_grey_small_, frame_grey_small_, window_, &response);
  const double scale = static_cast<double>(bgr.cols) / background_grey_small_.cols;
  evidence->status.camera_shift_px = static_cast<float>(std::hypot(shift.x, shift.y) * scale);
  evidence->status.moving_camera = evidence->status.camera_shift_px > options_.max_camera_shift_px;
}

void EvidenceExtractor::Compute(const cv::Mat& bgr, Evidence* evidence) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw InputError("evidence: frames must be non-empty 8-bit colour images");
  }
  const cv::Size size = background_.size();
  if (bgr.size() != size) {
    throw InputError("evidence: frame is " + SizeText(bgr.size()) + " but the background is " +
                     SizeText(size));
  }
  Ensure(&evidence->silhouette, size, CV_8UC1);
  Ensure(&evidence->foreground, size, CV_32FC1);
  Ensure(&evidence->distance_inside, size, CV_32FC1);
  Ensure(&evidence->distance_outside, size, CV_32FC1);
  Ensure(&evidence->gradient_magnitude, size, CV_32FC1);
  Ensure(&evidence->gradient_orientation, size, CV_32FC1);
  Ensure(&evidence->hue, size, CV_32FC1);
  Ensure(&evidence->saturation, size, CV_32FC1);
  Ensure(&evidence->intensity, size, CV_32FC1);
  Ensure(&strong_, size, CV_8UC1);
  Ensure(&weak_, size, CV_8UC1);
  Ensure(&inverse_, size, CV_8UC1);
  Ensure(&core_, size, CV_8UC1);
  Ensure(&shadow_, size, CV_8UC1);
  row_levels_.resize(static_cast<size_t>(size.width));
  for (cv::Mat& plane : planes_) Ensure(&plane, size, CV_8UC1);
  for (cv::Mat& plane : float_planes_) Ensure(&plane, size, CV_32FC1);
  Ensure(&grad_x_, size, CV_32FC1);
  Ensure(&grad_y_, size, CV_32FC1);
  Ensure(&holes_, size, CV_8UC1);
  Ensure(&labels_, size, CV_32SC1);
  // At most one provisional label per two pixels (4-connected, a checkerboard).
  const size_t max_labels = static_cast<size_t>(size.area()) / 2 + 2;
  if (label_parent_.capacity() < max_labels) {
    label_parent_.reserve(max_labels);
    label_final_.reserve(max_labels);
    stats_.create(static_cast<int>(max_labels), 5, CV_32SC1);
  }
  Ensure(&columns_, size, CV_32FC1);
  const size_t longest = static_cast<size_t>(std::max(size.width, size.height)) + 2;
  if (line_.size() < longest) {
    line_.resize(longest);
    envelope_v_.resize(longest);
    envelope_z_.resize(longest + 1);
  }
  Ensure(&contrast_, size, CV_32FC1);
  FrameStatus& status = evidence->status;
  status = FrameStatus();

  Colour(bgr, evidence);

  // Global brightness: the median ratio of frame to background intensity.
  ratios_.clear();
  for (int y = kRatioStep / 2; y < size.height; y += kRatioStep) {
    const float* in = evidence->intensity.ptr<float>(y);
    const float* bg = background_intensity_.ptr<float>(y);
    for (int x = kRatioStep / 2; x < size.width; x += kRatioStep) {
      if (bg[x] > 0.02f) ratios_.push_back(in[x] / bg[x]);
    }
  }
  float ratio = 1.0f;
  if (!ratios_.empty()) {
    auto mid = ratios_.begin() + static_cast<std::ptrdiff_t>(ratios_.size() / 2);
    std::nth_element(ratios_.begin(), mid, ratios_.end());
    ratio = *mid;
  }
  status.brightness_ratio = ratio;
  status.lighting_change = std::abs(ratio - 1.0f) > options_.max_brightness_change;

  gain_ = options_.compensate_gain ? ratio : 1.0f;
  ForegroundScores(gain_, evidence);
  SelectAthlete(bgr, evidence);

  Distances(evidence);
  if (options_.appearance_model) LearnAppearance(bgr, *evidence);

  Gradients(evidence->intensity);
  cv::cartToPolar(grad_x_, grad_y_, evidence->gradient_magnitude, evidence->gradient_orientation);

  EstimateCamera(bgr, evidence);

  if (options_.update_rate > 0.0f && !status.moving_camera && !status.lighting_change) {
    // Live cameras: learn slowly where there is no person (with a margin).
    cv::threshold(evidence->distance_outside, grad_x_, 3.0, 255.0, cv::THRESH_BINARY_INV);
    grad_x_.convertTo(inverse_, CV_8U);
    background_.Update(bgr, inverse_, options_.update_rate);
    UpdateInverseVariance();
    cv::transform(background_.mean(), background_intensity_,
                  cv::Matx13f(1.0f, 1.0f, 1.0f) * (1.0f / (3.0f * 255.0f)));
  }
}

void ReplaceSilhouette(const cv::Mat& silhouette, Evidence* evidence) {
  if (!evidence->silhouette.empty() && silhouette.size() != evidence->silhouette.size()) {
    throw InputError("a silhouette of " + std::to_string(silhouette.cols) + "x" +
                     std::to_string(silhouette.rows) + " for frames of " +
                     std::to_string(evidence->silhouette.cols) + "x" + std::to_string(evidence->silhouette.rows));
  }
  cv::threshold(silhouette, evidence->silhouette, 127, 255, cv::THRESH_BINARY);
  const cv::Mat inverse = 255 - evidence->silhouette;
  cv::distanceTransform(inverse, evidence->distance_outside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::distanceTransform(evidence->silhouette, evidence->distance_inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const cv::Size size = silhouette.size();
  for (cv::Mat* image : {&evidence->gradient_magnitude, &evidence->gradient_orientation, &evidence->hue,
                         &evidence->saturation, &evidence->intensity}) {
    if (image->size() != size) *image = cv::Mat::zeros(size, CV_32FC1);
  }
  if (evidence->foreground.size() != size) evidence->foreground = cv::Mat::zeros(size, CV_32FC1);
  evidence->silhouette.convertTo(evidence->foreground, CV_32FC1, 1.0 / 255);
  const cv::Rect box = cv::boundingRect(evidence->silhouette);
  FrameStatus& status = evidence->status;
  status.athlete_box = box;
  status.no_person = box.area() == 0;
  if (status.no_person) evidence->distance_outside.setTo(static_cast<float>(size.width + size.height));
  status.people = status.no_person ? 0 : 1;
  status.several_people = false;
  status.cut_by_border = !status.no_person && (box.x <= 0 || box.y <= 0 || box.br().x >= size.width ||
                                               box.br().y >= size.height);
  status.foreground_fraction = static_cast<float>(cv::countNonZero(evidence->silhouette)) / size.area();
}

}  // namespace takeoff::vision
