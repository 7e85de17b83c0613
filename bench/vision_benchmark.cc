// Benchmarks of the vision module: the evidence of one frame (silhouette,
// distance transforms, gradients, HSI colour, status) on one core, at
// 320x240 and 640x480. Frames are built outside the timed loop and cycled.
//
// BM_Evidence also counts heap allocations per frame after the first frames
// (`allocs_per_frame`, which the design wants 0): this program replaces
// malloc and its kin with counting wrappers around glibc's own, so every
// allocation counts, OpenCV's internal ones included. (Not in sanitizer
// builds, which replace them themselves.)
#include <benchmark/benchmark.h>

#include <atomic>
#include <cerrno>
#include <cstddef>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "takeoff/vision/background.h"
#include "takeoff/vision/evidence.h"

#if !defined(__SANITIZE_ADDRESS__)
#define TAKEOFF_COUNT_ALLOCATIONS 1
namespace {
std::atomic<long> allocations{0};
}  // namespace
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* pointer, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void* malloc(size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
void* memalign(size_t alignment, size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** pointer, size_t alignment, size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  *pointer = __libc_memalign(alignment, size);
  return *pointer != nullptr ? 0 : ENOMEM;
}
}
#endif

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

// Evidence of one frame; args: width, height.
void BM_Evidence(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Size size(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  cv::Mat scene;
  std::vector<cv::Mat> frames;
  MakeFrames(size, 16, &scene, &frames);
  EvidenceExtractor extractor(BackgroundModel::FromImage(scene, 2.0f));
  Evidence evidence;
  for (const cv::Mat& frame : frames) extractor.Compute(frame, &evidence);  // first frames
  size_t i = 0;
#ifdef TAKEOFF_COUNT_ALLOCATIONS
  const long allocations_before = allocations.load();
#endif
  for (auto _ : state) {
    extractor.Compute(frames[i++ % frames.size()], &evidence);
    benchmark::DoNotOptimize(evidence.silhouette.data);
    benchmark::ClobberMemory();
  }
#ifdef TAKEOFF_COUNT_ALLOCATIONS
  state.counters["allocs_per_frame"] =
      static_cast<double>(allocations.load() - allocations_before) /
      static_cast<double>(state.iterations());
#endif
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Evidence)->Args({320, 240})->Args({640, 480})->Unit(benchmark::kMillisecond);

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
