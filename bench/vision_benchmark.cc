// Benchmarks of the vision module: the evidence of one frame (silhouette,
// distance transforms, gradients, HSI colour, status) on one core, at
// 320x240 and 640x480. Frames are built outside the timed loop and cycled.
//
// BM_Evidence also counts heap allocations per frame after the first frames
// (`allocs_per_frame`, which the design wants 0): this program replaces
// malloc and its kin with counting wrappers around glibc's own, so every
// allocation counts, OpenCV's internal ones included (bench/allocation_counter.h).
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "takeoff/vision/background.h"
#include "takeoff/vision/evidence.h"
#include "bench/allocation_counter.h"


namespace takeoff::vision {
namespace {

// A textured scene, and `count` noisy frames of it with a moving figure.
void MakeFrames(cv::Size size, int count, cv::Mat* scene, std::vector<cv::Mat>* frames) {
  cv::RNG rng(1);
  cv::Mat texture(size, CV_8UC3);
  rng.fill(texture, cv::RNG::UNIFORM, cv::Scalar::all(40), cv::Scalar::all(200));
  cv::GaussianBlur(texture, *scene, cv::Size(0, 0), 2.0);
  for (int i = 0; i < count; ++i) {
    cv::Mat frame = scene->clone();
    const int w = size.width / 16, h = size.height / 2;
    cv::rectangle(frame, cv::Rect(size.width / 4 + i * 3, size.height / 4, w, h),
                  cv::Scalar(30, 40, 200), -1);
    cv::Mat noise(size, CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(2));
    cv::add(frame, noise, frame, cv::noArray(), CV_8UC3);
    frames->push_back(frame);
  }
}

// Evidence of one frame with `options`; args: width, height.
void RunEvidence(benchmark::State& state, const EvidenceOptions& options) {
  cv::setNumThreads(1);
  const cv::Size size(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  cv::Mat scene;
  std::vector<cv::Mat> frames;
  MakeFrames(size, 16, &scene, &frames);
  EvidenceExtractor extractor(BackgroundModel::FromImage(scene, 2.0f), options);
  Evidence evidence;
  for (const cv::Mat& frame : frames) extractor.Compute(frame, &evidence);  // first frames
  size_t i = 0;
  const long allocations_before = takeoff::bench::HeapAllocations();
  for (auto _ : state) {
    extractor.Compute(frames[i++ % frames.size()], &evidence);
    benchmark::DoNotOptimize(evidence.silhouette.data);
    benchmark::ClobberMemory();
  }
  if constexpr (takeoff::bench::kCountsAllocations) {
    state.counters["allocs_per_frame"] =
        static_cast<double>(takeoff::bench::HeapAllocations() - allocations_before) /
        static_cast<double>(state.iterations());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Evidence(benchmark::State& state) { RunEvidence(state, EvidenceOptions()); }
BENCHMARK(BM_Evidence)->Args({320, 240})->Args({640, 480})->Unit(benchmark::kMillisecond);

// The same without the colour models of athlete and shadows (what they cost).
void BM_EvidenceWithoutAppearance(benchmark::State& state) {
  EvidenceOptions options;
  options.appearance_model = false;
  RunEvidence(state, options);
}
BENCHMARK(BM_EvidenceWithoutAppearance)
    ->Args({320, 240})
    ->Args({640, 480})
    ->Unit(benchmark::kMillisecond);

// The same with the outline refinement as before session 7: every pixel
// within 2 px of the outline judged (no peel), Euclidean colour distances.
void BM_EvidenceWithoutPeel(benchmark::State& state) {
  EvidenceOptions options;
  options.peel_outline = false;
  options.outline_chroma_weight = 1.0f;
  RunEvidence(state, options);
}
BENCHMARK(BM_EvidenceWithoutPeel)
    ->Args({320, 240})
    ->Args({640, 480})
    ->Unit(benchmark::kMillisecond);

// Learning the background from 48 frames (the first pass of `takeoff evidence`).
void BM_LearnBackground(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Size size(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  cv::Mat scene;
  std::vector<cv::Mat> frames;
  MakeFrames(size, 48, &scene, &frames);
  for (auto _ : state) {
    BackgroundLearner learner;
    for (const cv::Mat& frame : frames) learner.Add(frame);
    benchmark::DoNotOptimize(learner.Learn().mean().data);
  }
}
BENCHMARK(BM_LearnBackground)->Args({320, 240})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace takeoff::vision

BENCHMARK_MAIN();
