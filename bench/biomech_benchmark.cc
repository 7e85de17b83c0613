// Biomechanics on a 300-frame series (5 s at 60 fps, one jump, 5 mm noise):
// contact, jumps and phases; the motion vector with derivatives; what-if.
//   build/bench/biomech_benchmark

#include <benchmark/benchmark.h>

#include <vector>

#include "../tests/biomech/synthetic_jump.h"
#include "takeoff/biomech/analysis.h"
#include "takeoff/biomech/what_if.h"
#include "takeoff/motion/motion_vector.h"

namespace takeoff {
namespace {

constexpr int kNumFrames = 300;
constexpr int kNumSeries = 8;  // cycled so the cache does not flatter

std::vector<BodySeries> MakeInputs() {
  std::vector<BodySeries> inputs;
  for (int i = 0; i < kNumSeries; ++i) {
    testing::SyntheticSeriesSpec spec;
    spec.fps = 60.0;
    spec.noise_m = 0.005;
    spec.seed = 100 + i;
    spec.jumps[0].stand_before_s = 1.2 + 0.01 * i;
    spec.stand_after_s = 5.0;
    BodySeries series = testing::MakeSyntheticSeries(spec).series;
    series.samples.resize(kNumFrames);
    series.joint_angles_rad = Eigen::MatrixXd::Random(32, kNumFrames);
    inputs.push_back(series);
  }
  return inputs;
}

void BM_AnalyzeJumps(benchmark::State& state) {
  const std::vector<BodySeries> inputs = MakeInputs();
  const JumpAnalysisOptions options;
  int i = 0;
  for (auto _ : state) {
    JumpAnalysis analysis = AnalyzeJumps(inputs[i++ % kNumSeries], options);
    benchmark::DoNotOptimize(analysis);
  }
  state.SetItemsProcessed(state.iterations() * kNumFrames);
}
BENCHMARK(BM_AnalyzeJumps);

void BM_ComputeMotionSeries(benchmark::State& state) {
  const std::vector<BodySeries> inputs = MakeInputs();
  const SavitzkyGolayFilter::Options options;
  int i = 0;
  for (auto _ : state) {
    MotionSeries motion = ComputeMotionSeries(inputs[i++ % kNumSeries], options);
    benchmark::DoNotOptimize(motion);
  }
  state.SetItemsProcessed(state.iterations() * kNumFrames);
}
BENCHMARK(BM_ComputeMotionSeries);

void BM_LiveMotionVector(benchmark::State& state) {
  const std::vector<BodySeries> inputs = MakeInputs();
  LiveMotionVector live(MotionVectorLayout(32), {}, 60.0);
  int i = 0;
  for (auto _ : state) {
    const BodySeries& series = inputs[i++ % kNumSeries];
    for (int f = 0; f < kNumFrames; ++f) {
      benchmark::DoNotOptimize(live.Update(series.samples[f], series.joint_angles_rad.col(f)));
    }
  }
  state.SetItemsProcessed(state.iterations() * kNumFrames);
}
BENCHMARK(BM_LiveMotionVector);

void BM_AnalyzeWhatIf(benchmark::State& state) {
  const TakeoffConditions conditions{3.1, 0.72, 1.05, 1.0};
  for (auto _ : state) {
    WhatIfAnalysis w = AnalyzeWhatIf(conditions, JumpGoal::kDistance, {});
    benchmark::DoNotOptimize(w);
  }
}
BENCHMARK(BM_AnalyzeWhatIf);

}  // namespace
}  // namespace takeoff

BENCHMARK_MAIN();
