#include "takeoff/vision/background.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <opencv2/imgproc.hpp>
#include <string>

#include "takeoff/core/error.h"
#include "takeoff/core/parallel_for.h"
#include "takeoff/vision/evidence.h"

namespace takeoff::vision {
namespace {

constexpr float kMaxNoiseRatio = 4.0f;  // cap of a pixel's noise over the scene's median
// A sample continues a resolved neighbour's background within never_seen_sigmas
// of the neighbour's noise, but at most this many times the scene's median
// noise: the spread of a pixel the athlete covers is inflated (up to
// kMaxNoiseRatio), and with it the mixed pixels along a still athlete's
// outline passed as continuing the wall, one step after another, until the
// athlete's colour was in the background.
constexpr float kMaxContinuityNoise = 2.0f;
constexpr float kHalfWidthToSigma = 0.6745f;  // half the width of a standard normal's shortest half

std::string SizeText(const cv::Size& size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

// Median of the first n values (reorders them).
float MedianOf(float* values, int n) {
  float* mid = values + n / 2;
  std::nth_element(values, mid, values + n);
  return *mid;
}

}  // namespace

BackgroundModel::BackgroundModel(cv::Mat mean, cv::Mat sigma)
    : mean_(std::move(mean)), sigma_(std::move(sigma)) {
  if (mean_.type() != CV_32FC3 || sigma_.type() != CV_32FC3 || mean_.size() != sigma_.size()) {
    throw UsageError("BackgroundModel: mean and sigma must be CV_32FC3 images of one size");
  }
}

BackgroundModel BackgroundModel::FromImage(const cv::Mat& bgr, float sigma) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw InputError("background image must be a non-empty 8-bit colour image");
  }
  CheckOption(sigma > 0.0f, "sigma", sigma, "sigma > 0");
  cv::Mat mean;
  bgr.convertTo(mean, CV_32FC3);
  return BackgroundModel(mean, cv::Mat(bgr.size(), CV_32FC3, cv::Scalar::all(sigma)));
}

void BackgroundModel::Update(const cv::Mat& bgr, const cv::Mat& foreground, float rate) {
  if (empty()) throw UsageError("BackgroundModel::Update: the model is empty");
  if (bgr.size() != size() || bgr.type() != CV_8UC3 || foreground.size() != size() ||
      foreground.type() != CV_8UC1) {
    throw InputError("background update: frame " + SizeText(bgr.size()) + " and mask " +
                     SizeText(foreground.size()) + " must match the background's " +
                     SizeText(size()));
  }
  CheckOption(rate >= 0.0f && rate <= 1.0f, "rate", rate, "0 <= rate <= 1");
  for (int y = 0; y < bgr.rows; ++y) {
    const uint8_t* in = bgr.ptr<uint8_t>(y);
    const uint8_t* fg = foreground.ptr<uint8_t>(y);
    float* mean = mean_.ptr<float>(y);
    float* sigma = sigma_.ptr<float>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      if (fg[x] != 0) continue;
      for (int c = 0; c < 3; ++c) {
        const int i = 3 * x + c;
        const float d = static_cast<float>(in[i]) - mean[i];
        mean[i] += rate * d;
        sigma[i] = std::sqrt((1.0f - rate) * sigma[i] * sigma[i] + rate * d * d);
      }
    }
  }
}

void BackgroundLearnerOptions::Check() const {
  CheckOption(max_samples >= 3, "max_samples", max_samples, "max_samples >= 3");
  CheckOption(min_sigma > 0.0f, "min_sigma", min_sigma, "min_sigma > 0");
  CheckOption(change_sigmas > 0.0f, "change_sigmas", change_sigmas, "change_sigmas > 0");
  CheckOption(stable_fraction > 0.5f && stable_fraction <= 1.0f, "stable_fraction",
              stable_fraction, "0.5 < stable_fraction <= 1");
  CheckOption(never_seen_sigmas > 0.0f, "never_seen_sigmas", never_seen_sigmas,
              "never_seen_sigmas > 0");
  CheckOption(enclosure_fraction > 0.0f && enclosure_fraction <= 1.0f, "enclosure_fraction",
              enclosure_fraction, "0 < enclosure_fraction <= 1");
  CheckOption(min_change_fraction >= 0.0f && min_change_fraction < 1.0f, "min_change_fraction",
              min_change_fraction, "0 <= min_change_fraction < 1");
  CheckOption(second_passes >= 0, "second_passes", second_passes, "second_passes >= 0");
  CheckOption(second_pass_margin >= 0, "second_pass_margin", second_pass_margin,
              "second_pass_margin >= 0");
  CheckOption(second_pass_share > 0.0f && second_pass_share <= 1.0f, "second_pass_share",
              second_pass_share, "0 < second_pass_share <= 1");
}

BackgroundLearner::BackgroundLearner(const Options& options) : options_(options) {
  options_.Check();
}

void BackgroundLearner::Add(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw InputError("background learner: frames must be non-empty 8-bit colour images");
  }
  if (!samples_.empty() && bgr.size() != samples_.front().size()) {
    throw InputError("background learner: frame is " + SizeText(bgr.size()) +
                     " but earlier frames are " + SizeText(samples_.front().size()));
  }
  if (fed_++ % stride_ != 0) return;
  samples_.push_back(bgr.clone());
  if (static_cast<int>(samples_.size()) >= options_.max_samples) {
    // Keep every other sample; the stride doubles so the spacing stays even.
    size_t kept = 0;
    for (size_t i = 0; i < samples_.size(); i += 2) samples_[kept++] = samples_[i];
    samples_.resize(kept);
    stride_ *= 2;  // frames fed so far keep their indices; kept ones are multiples of stride_
  }
}

BackgroundModel BackgroundLearner::Learn(BackgroundSummary* summary) const {
  if (samples_.empty()) throw InputError("background learner: no frames to learn from");
  BackgroundModel model = LearnFirst(summary);
  if (summary != nullptr) summary->relearned_fraction = 0;
  if (samples_.size() < 3) return model;
  // Each pass finds more of the athlete with a better background, and so
  // frees the samples more exactly (19, legs never uncovered: 0.632 after
  // one pass, 0.665 after two, 0.666 after three; 02 loses 0.004, 0.011,
  // 0.016: a shadow at the feet).
  for (int pass = 0; pass < options_.second_passes; ++pass) model = LearnAgain(model, summary);
  return model;
}

BackgroundModel BackgroundLearner::LearnAgain(const BackgroundModel& first,
                                              BackgroundSummary* summary) const {
  // The first pass resolves what no sample shows uncovered from the
  // neighbours, and a still athlete's colour can creep in; but the athlete
  // found with it in each sample marks where that sample is not background.
  // Each pixel's median over the samples that leave it free (the athlete
  // dilated by a margin: mixed and blurred pixels; and cast shadows), where
  // enough do.
  const int n = static_cast<int>(samples_.size());
  const int rows = samples_.front().rows, cols = samples_.front().cols;
  std::vector<cv::Mat> free(static_cast<size_t>(n));
  {
    // The outline refinement as it was before the peel and the luma weight
    // (every pixel within 2 px of the outline judged, Euclidean colour
    // distances): measured better for the passes (with the peel here too,
    // dev set 0.8316 against 0.8324, 19 0.657 against 0.684;
    // docs/vision.md), why was not traced.
    EvidenceOptions evidence_options;
    evidence_options.peel_outline = false;
    evidence_options.outline_chroma_weight = 1.0f;
    EvidenceExtractor extractor(first, evidence_options);
    Evidence evidence;
    const cv::Mat kernel = cv::getStructuringElement(
        cv::MORPH_ELLIPSE, cv::Size(2 * options_.second_pass_margin + 1, 2 * options_.second_pass_margin + 1));
    for (int k = 0; k < n; ++k) {
      extractor.Compute(samples_[static_cast<size_t>(k)], &evidence);
      cv::Mat grown;
      cv::dilate(evidence.silhouette, grown, kernel);
      // Cast shadows are not background either (learned into the floor,
      // the floor without them showed as foreground).
      free[static_cast<size_t>(k)] = (grown == 0) & (extractor.shadow() == 0);
    }
  }
  cv::Mat mean = first.mean().clone();
  const cv::Mat& sigma = first.sigma();
  const int needed = std::max(1, static_cast<int>(std::ceil(options_.second_pass_share * n)));
  int changed = 0;
  std::vector<float> values(static_cast<size_t>(n));
  for (int y = 0; y < rows; ++y) {
    float* out = mean.ptr<float>(y);
    const float* sig = sigma.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      int m = 0;
      for (int k = 0; k < n; ++k) m += free[static_cast<size_t>(k)].ptr<uint8_t>(y)[x] != 0 ? 1 : 0;
      if (m == n || m < needed) continue;  // never covered (the first pass is right) or too few
      bool moved = false;
      for (int c = 0; c < 3; ++c) {
        int j = 0;
        for (int k = 0; k < n; ++k) {
          if (free[static_cast<size_t>(k)].ptr<uint8_t>(y)[x] == 0) continue;
          values[static_cast<size_t>(j++)] = samples_[static_cast<size_t>(k)].ptr<uint8_t>(y)[3 * x + c];
        }
        const float median = MedianOf(values.data(), j);
        moved = moved || std::abs(median - out[3 * x + c]) > options_.change_sigmas * sig[3 * x + c];
        out[3 * x + c] = median;
      }
      changed += moved ? 1 : 0;
    }
  }
  if (summary != nullptr) summary->relearned_fraction += static_cast<double>(changed) / (rows * cols);
  return BackgroundModel(mean, sigma.clone());
}

BackgroundModel BackgroundLearner::LearnFirst(BackgroundSummary* summary) const {
  const int n = static_cast<int>(samples_.size());
  const int rows = samples_.front().rows;
  const int cols = samples_.front().cols;
  const int pixels = rows * cols;
  std::vector<const uint8_t*> data(n);
  std::vector<cv::Mat> continuous(n);
  for (int k = 0; k < n; ++k) {
    continuous[k] = samples_[k].isContinuous() ? samples_[k] : samples_[k].clone();
    data[k] = continuous[k].ptr<uint8_t>();
  }

  // 1. Per-pixel median, and the noise from the shortest half of the
  // samples: the narrowest range holding half of them spans +-0.674 std-devs
  // of a normal distribution, whatever the other half does. An athlete who
  // covers a pixel in up to half the samples therefore does not inflate its
  // noise (a percentile of |deviation| from the median would be the
  // athlete's distance once they cover more than a quarter of the samples).
  cv::Mat median(rows, cols, CV_32FC3), mad_sigma(rows, cols, CV_32FC3);
  float* med = median.ptr<float>();
  float* mad = mad_sigma.ptr<float>();
  const int half = n / 2 + 1;
  ParallelFor(rows, 16, 0, [&](int, int begin, int end) {
    std::vector<float> values(n);
    for (int i = begin * cols * 3; i < end * cols * 3; ++i) {
      for (int k = 0; k < n; ++k) values[k] = data[k][i];
      std::sort(values.begin(), values.end());
      med[i] = values[n / 2];
      float width = std::numeric_limits<float>::max();
      for (int k = 0; k + half <= n; ++k) width = std::min(width, values[k + half - 1] - values[k]);
      mad[i] = width / (2.0f * kHalfWidthToSigma);
    }
  });
  // The scene's typical noise per channel: the median of the per-pixel noise.
  std::array<float, 3> global_sigma{};
  {
    std::vector<float> channel(pixels);
    for (int c = 0; c < 3; ++c) {
      for (int p = 0; p < pixels; ++p) channel[p] = mad[3 * p + c];
      global_sigma[c] = std::max(MedianOf(channel.data(), pixels), options_.min_sigma);
    }
  }
  // Compression noise is spatially correlated: a pixel's noise is at least
  // that of its 3x3 neighbours.
  cv::dilate(mad_sigma, mad_sigma, cv::Mat());
  cv::Mat sigma(rows, cols, CV_32FC3);
  float* sig = sigma.ptr<float>();
  for (int p = 0; p < pixels; ++p) {
    for (int c = 0; c < 3; ++c) {
      // A pixel the athlete covers often has an inflated spread (which would
      // also make it look stable): no pixel is trusted to be noisier than
      // kMaxNoiseRatio times the scene's typical pixel.
      sig[3 * p + c] = std::clamp(mad[3 * p + c], std::max(0.7f * global_sigma[c], options_.min_sigma),
                                  kMaxNoiseRatio * global_sigma[c]);
    }
  }

  // 2. Stable pixels: (almost) every sample agrees with the median.
  cv::Mat stable(rows, cols, CV_8UC1);
  uint8_t* st = stable.ptr<uint8_t>();
  const int needed = static_cast<int>(std::ceil(options_.stable_fraction * n));
  ParallelFor(rows, 16, 0, [&](int, int begin, int end) {
    for (int p = begin * cols; p < end * cols; ++p) {
      int agree = 0;
      for (int k = 0; k < n; ++k) {
        bool close = true;
        for (int c = 0; c < 3 && close; ++c) {
          const int i = 3 * p + c;
          close = std::abs(data[k][i] - med[i]) <= options_.change_sigmas * sig[i];
        }
        agree += close ? 1 : 0;
      }
      st[p] = agree >= needed ? 255 : 0;
    }
  });
  // Stable pixels may be an athlete who never moved there: a front view's
  // legs, which only move up and down, are stable, and so are the mixed
  // pixels along their sides, which join them to the stable wall. The still
  // legs lie between parts that move, the hips and torso above and the feet
  // below (uncovered in flight), so a stable pixel with changing pixels both
  // above and below it, within enclosure_fraction of the image height, is
  // not trusted as a seed; of the others, only those connected to the image
  // border are (a stable island inside changing pixels may be an athlete
  // too). The untrusted stable pixels are resolved below like the changing
  // ones. (Left and right as well cost more than they gained: between the
  // arms and the body, and on a textured floor beside the feet, the wall
  // itself was distrusted.)
  cv::Mat seeds = stable.clone();
  {
    // Changing pixels that count: pieces of at least min_change_fraction of
    // the image (not isolated compression speckle).
    cv::Mat change_labels, change_stats, centroids;
    const cv::Mat changing = stable == 0;
    const int pieces =
        cv::connectedComponentsWithStats(changing, change_labels, change_stats, centroids, 8, CV_32S);
    const int min_piece = static_cast<int>(std::ceil(options_.min_change_fraction * pixels));
    std::vector<uint8_t> counts(static_cast<size_t>(pieces), 0);
    for (int l = 1; l < pieces; ++l) {
      counts[static_cast<size_t>(l)] = change_stats.at<int>(l, cv::CC_STAT_AREA) >= min_piece ? 1 : 0;
    }
    const int* change_lab = change_labels.ptr<int>();
    const int reach = static_cast<int>(std::lround(options_.enclosure_fraction * rows));
    std::vector<uint8_t> above(static_cast<size_t>(rows));
    uint8_t* sd = seeds.ptr<uint8_t>();
    for (int x = 0; x < cols; ++x) {
      int seen = -(reach + 1);
      for (int y = 0; y < rows; ++y) {
        if (counts[static_cast<size_t>(change_lab[y * cols + x])] != 0) seen = y;
        above[static_cast<size_t>(y)] = y - seen <= reach ? 1 : 0;
      }
      seen = rows + reach + 1;
      for (int y = rows - 1; y >= 0; --y) {
        if (counts[static_cast<size_t>(change_lab[y * cols + x])] != 0) seen = y;
        if (above[static_cast<size_t>(y)] != 0 && seen - y <= reach) sd[y * cols + x] = 0;
      }
    }
  }
  cv::Mat labels;
  const int count = cv::connectedComponents(seeds, labels, 8, CV_32S);
  std::vector<uint8_t> touches_border(count, 0);
  for (int x = 0; x < cols; ++x) {
    touches_border[labels.at<int>(0, x)] = 1;
    touches_border[labels.at<int>(rows - 1, x)] = 1;
  }
  for (int y = 0; y < rows; ++y) {
    touches_border[labels.at<int>(y, 0)] = 1;
    touches_border[labels.at<int>(y, cols - 1)] = 1;
  }
  std::vector<uint8_t> resolved(pixels, 0);
  const int* lab = labels.ptr<int>();
  int num_stable = 0;
  const uint8_t* sd = seeds.ptr<uint8_t>();
  for (int p = 0; p < pixels; ++p) {
    if (sd[p] != 0 && touches_border[lab[p]] != 0) {
      resolved[p] = 1;
      ++num_stable;
    }
  }

  cv::Mat mean = median.clone();
  float* out = mean.ptr<float>();
  int unseen = 0;
  if (num_stable > 0) {
    // 3. Resolve the changing (and untrusted stable) pixels best match first
    // (Dijkstra-like): a pixel's key is the smallest distance between one of
    // its samples and the background of a resolved neighbour (in that
    // neighbour's noise, capped at kMaxContinuityNoise), so pixels that clearly continue
    // their surroundings go first, and one seen only across an edge of the
    // texture waits until a neighbour on its own side is resolved.
    std::vector<float> best_d2(pixels, std::numeric_limits<float>::max());
    std::vector<int> best_sample(pixels, 0);
    using Entry = std::pair<float, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    auto offer_neighbours = [&](int q) {
      const int y = q / cols, x = q % cols;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int yy = y + dy, xx = x + dx;
          if (yy < 0 || yy >= rows || xx < 0 || xx >= cols) continue;
          const int p = yy * cols + xx;
          if (resolved[p] != 0) continue;
          for (int k = 0; k < n; ++k) {
            float d2 = 0.0f;
            for (int c = 0; c < 3; ++c) {
              const float d = (data[k][3 * p + c] - out[3 * q + c]) /
                              std::min(sig[3 * q + c], kMaxContinuityNoise * global_sigma[c]);
              d2 += d * d;
            }
            if (d2 < best_d2[p]) {
              best_d2[p] = d2;
              best_sample[p] = k;
            }
          }
          queue.push({best_d2[p], p});
        }
      }
    };
    for (int p = 0; p < pixels; ++p) {
      if (resolved[p] != 0) offer_neighbours(p);
    }
    std::vector<float> cluster(n);
    const float unseen_d2 = options_.never_seen_sigmas * options_.never_seen_sigmas * 3.0f;
    while (!queue.empty()) {
      const auto [key, p] = queue.top();
      queue.pop();
      if (resolved[p] != 0 || key > best_d2[p]) continue;  // stale entry
      const int y = p / cols, x = p % cols;
      std::array<float, 3> ref{}, ref_sigma{};
      int num = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int yy = y + dy, xx = x + dx;
          if (yy < 0 || yy >= rows || xx < 0 || xx >= cols) continue;
          const int q = yy * cols + xx;
          if (resolved[q] == 0) continue;
          for (int c = 0; c < 3; ++c) {
            ref[c] += out[3 * q + c];
            ref_sigma[c] += sig[3 * q + c];
          }
          ++num;
        }
      }
      for (int c = 0; c < 3; ++c) {
        ref[c] /= static_cast<float>(num);
        ref_sigma[c] /= static_cast<float>(num);
      }
      if (best_d2[p] > unseen_d2) {
        // No sample continues the surroundings: never uncovered.
        for (int c = 0; c < 3; ++c) {
          out[3 * p + c] = ref[c];
          sig[3 * p + c] = ref_sigma[c];
        }
        ++unseen;
      } else {
        // The median of the samples that agree with the chosen one, channel
        // by channel. (Agreement in all three channels at once was tried:
        // on the real clip sports2d-demo it put the athlete's dark torso
        // into the background, a ghost that the following then kept.)
        const int best = best_sample[p];
        for (int c = 0; c < 3; ++c) {
          const int i = 3 * p + c;
          const float centre = data[best][i];
          int m = 0;
          for (int k = 0; k < n; ++k) {
            if (std::abs(data[k][i] - centre) <= options_.change_sigmas * ref_sigma[c]) {
              cluster[m++] = data[k][i];
            }
          }
          out[i] = MedianOf(cluster.data(), m);
          sig[i] = std::max(ref_sigma[c], 0.7f * global_sigma[c]);
        }
      }
      resolved[p] = 1;
      offer_neighbours(p);
    }
  }

  if (summary != nullptr) {
    summary->frames_fed = fed_;
    summary->samples = n;
    summary->stable_fraction = static_cast<double>(num_stable) / pixels;
    summary->unseen_fraction = static_cast<double>(unseen) / pixels;
    summary->noise_sigma = (global_sigma[0] + global_sigma[1] + global_sigma[2]) / 3.0f;
  }
  return BackgroundModel(mean, sigma);
}

}  // namespace takeoff::vision
