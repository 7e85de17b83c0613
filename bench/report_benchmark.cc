// Speed of the coach outputs: one overlay frame (what a live window pays per
// frame) at 320x240 and 1080p, and the whole-clip texts (frames.csv, .trc,
// .bvh, report.html) of a 300-frame analysis.
//   build/bench/report_benchmark

#include <benchmark/benchmark.h>

#include "../tests/report/synthetic_analysis.h"  // the tests' synthetic analysis
#include "takeoff/report/bvh_export.h"
#include "takeoff/report/frames_csv.h"
#include "takeoff/report/html_report.h"
#include "takeoff/report/overlay.h"
#include "takeoff/report/trc.h"

namespace takeoff::report {
namespace {

testing::SyntheticAnalysisSpec Spec(int width, int height, int frames) {
  testing::SyntheticAnalysisSpec spec;
  spec.num_frames = frames;
  spec.takeoff_frame = frames / 3;
  spec.landing_frame = frames / 3 + 20;
  spec.video_width = width;
  spec.video_height = height;
  return spec;
}

void BM_OverlayFrame(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0)), height = static_cast<int>(state.range(1));
  const io::AnalysisFile a = testing::SyntheticAnalysis(Spec(width, height, 60));
  OverlayRenderer renderer(CameraOf(a.camera), width, height, a.video.fps);
  const cv::Mat frame(height, width, CV_8UC3, cv::Scalar(90, 100, 110));
  cv::Mat out;
  int64_t k = 0;
  for (auto _ : state) {
    const size_t i = static_cast<size_t>(k % 60);
    renderer.Draw(k, frame, &a.frames[i], &a.jumps[0], 1, &out);
    benchmark::DoNotOptimize(out.data);
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::to_string(renderer.output_width()) + "x" +
                 std::to_string(renderer.output_height()));
}
BENCHMARK(BM_OverlayFrame)
    ->Args({320, 240})
    ->Args({640, 480})
    ->Args({1920, 1080})
    ->Unit(benchmark::kMillisecond);

void BM_FramesCsv(benchmark::State& state) {
  const io::AnalysisFile a = testing::SyntheticAnalysis(Spec(320, 240, 300));
  for (auto _ : state) benchmark::DoNotOptimize(FramesCsvText(a).size());
  state.SetItemsProcessed(state.iterations() * 300);
}
BENCHMARK(BM_FramesCsv)->Unit(benchmark::kMillisecond);

void BM_TrcAndBvh(benchmark::State& state) {
  const io::AnalysisFile a = testing::SyntheticAnalysis(Spec(320, 240, 300));
  for (auto _ : state) {
    benchmark::DoNotOptimize(TrcText(a, "k.trc").size());
    benchmark::DoNotOptimize(BvhText(a).size());
  }
  state.SetItemsProcessed(state.iterations() * 300);
}
BENCHMARK(BM_TrcAndBvh)->Unit(benchmark::kMillisecond);

void BM_ReportHtml(benchmark::State& state) {
  const io::AnalysisFile a = testing::SyntheticAnalysis(Spec(320, 240, 300));
  const ReportPage page{"Bench", 0, "clip.mp4", {}};
  for (auto _ : state) benchmark::DoNotOptimize(ReportHtml(a, page).size());
}
BENCHMARK(BM_ReportHtml)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace takeoff::report

BENCHMARK_MAIN();
