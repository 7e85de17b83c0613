// The learned keypoint detector's speed (docs/cue.md): one MoveNet run per
// frame (crop + network + decoding) for lightning and thunder on 1 and 2
// OpenCV threads, the decoding alone, and heap allocations per frame after
// the first. Needs the models of scripts/setup_models.sh.
//   build/bench/cue_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "bench/allocation_counter.h"
#include "takeoff/cue/keypoint_detector.h"

namespace {

using takeoff::cue::Detection;
using takeoff::cue::KeypointDetector;
using takeoff::cue::MovenetModel;

constexpr const char* kPhoto = "/usr/share/doc/opencv-doc/examples/data/basketball1.png";

KeypointDetector* Detector(MovenetModel model) {
  static std::unique_ptr<KeypointDetector> detectors[2];
  auto& d = detectors[model == MovenetModel::kThunder ? 1 : 0];
  if (!d) {
    KeypointDetector::Options options;
    options.model = model;
    d = std::make_unique<KeypointDetector>(options);
  }
  return d.get();
}

// One frame: crop, network, decoding. Args: model (0 lightning, 1 thunder), threads.
void BM_Detect(benchmark::State& state) {
  const auto model = state.range(0) == 1 ? MovenetModel::kThunder : MovenetModel::kLightning;
  cv::setNumThreads(static_cast<int>(state.range(1)));
  const cv::Mat photo = cv::imread(kPhoto, cv::IMREAD_COLOR);
  if (photo.empty()) {
    state.SkipWithError("basketball1.png missing: install opencv-doc");
    return;
  }
  KeypointDetector* detector = nullptr;
  try {
    detector = Detector(model);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const takeoff::cue::SquareCrop crop{100, 280, 440};
  detector->Detect(photo, crop);  // the first run allocates OpenCV's buffers
  const long allocations_before = takeoff::bench::HeapAllocations();
  for (auto _ : state) {
    const Detection& d = detector->Detect(photo, crop);
    benchmark::DoNotOptimize(d.keypoints[0].x);
  }
  if constexpr (takeoff::bench::kCountsAllocations) {
    state.counters["allocs_per_frame"] =
        static_cast<double>(takeoff::bench::HeapAllocations() - allocations_before) /
        static_cast<double>(state.iterations());
  }
  state.SetLabel(std::string(takeoff::cue::ModelName(model)));
  state.SetItemsProcessed(state.iterations());
  cv::setNumThreads(1);
}
BENCHMARK(BM_Detect)
    ->ArgNames({"thunder", "threads"})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The decoding alone (MoveNet's arg-maxes, in C++). Arg: model.
void BM_Decode(benchmark::State& state) {
  const auto model = state.range(0) == 1 ? MovenetModel::kThunder : MovenetModel::kLightning;
  cv::setNumThreads(1);
  const cv::Mat photo = cv::imread(kPhoto, cv::IMREAD_COLOR);
  KeypointDetector* detector = nullptr;
  try {
    detector = Detector(model);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  if (photo.empty()) {
    state.SkipWithError("basketball1.png missing: install opencv-doc");
    return;
  }
  const takeoff::cue::SquareCrop crop{100, 280, 440};
  const Detection& d = detector->Detect(photo, crop);
  Detection out;
  const long allocations_before = takeoff::bench::HeapAllocations();
  for (auto _ : state) {
    detector->Decode(d.heads, crop, &out);
    benchmark::DoNotOptimize(out.keypoints[0].x);
  }
  if constexpr (takeoff::bench::kCountsAllocations) {
    state.counters["allocs_per_frame"] =
        static_cast<double>(takeoff::bench::HeapAllocations() - allocations_before) /
        static_cast<double>(state.iterations());
  }
  state.SetLabel(std::string(takeoff::cue::ModelName(model)));
}
BENCHMARK(BM_Decode)->ArgName("thunder")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The crop alone (warp to S x S, BGR to RGB). Arg: model.
void BM_MakeInput(benchmark::State& state) {
  const auto model = state.range(0) == 1 ? MovenetModel::kThunder : MovenetModel::kLightning;
  cv::setNumThreads(1);
  const cv::Mat photo = cv::imread(kPhoto, cv::IMREAD_COLOR);
  KeypointDetector* detector = nullptr;
  try {
    detector = Detector(model);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  if (photo.empty()) {
    state.SkipWithError("basketball1.png missing: install opencv-doc");
    return;
  }
  cv::Mat rgb;
  detector->MakeInput(photo, {100, 280, 440}, &rgb);
  const long allocations_before = takeoff::bench::HeapAllocations();
  for (auto _ : state) {
    detector->MakeInput(photo, {100, 280, 440}, &rgb);
    benchmark::DoNotOptimize(rgb.data);
  }
  if constexpr (takeoff::bench::kCountsAllocations) {
    state.counters["allocs_per_frame"] =
        static_cast<double>(takeoff::bench::HeapAllocations() - allocations_before) /
        static_cast<double>(state.iterations());
  }
  state.SetLabel(std::string(takeoff::cue::ModelName(model)));
}
BENCHMARK(BM_MakeInput)->ArgName("thunder")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
