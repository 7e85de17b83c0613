// The recognizer on a 300-frame series (5 s at 60 fps, one jump, 5 mm
// noise) with the shipped model: features, emissions, constrained
// recognition (what the pipeline runs), offline decoding, and one online
// (fixed-lag) update.
//   build/bench/recognize_benchmark

#include <benchmark/benchmark.h>

#include <vector>

#include "../tests/biomech/synthetic_jump.h"
#include "takeoff/recognize/features.h"
#include "takeoff/recognize/model.h"
#include "takeoff/recognize/recognizer.h"

namespace takeoff::recognize {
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
    inputs.push_back(series);
  }
  return inputs;
}

std::vector<FeatureSeries> MakeFeatures() {
  std::vector<FeatureSeries> out;
  for (const BodySeries& s : MakeInputs()) out.push_back(ComputeFeatures(s));
  return out;
}

void BM_ComputeFeatures(benchmark::State& state) {
  const std::vector<BodySeries> inputs = MakeInputs();
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeFeatures(inputs[i++ % kNumSeries]));
  state.SetItemsProcessed(state.iterations() * kNumFrames);
}
BENCHMARK(BM_ComputeFeatures)->Unit(benchmark::kMicrosecond);

void BM_Emissions(benchmark::State& state) {
  const RecognizerModel& model = *ShippedModel();
  const std::vector<FeatureSeries> inputs = MakeFeatures();
  int i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(EmissionLogLikelihoods(model, inputs[i++ % kNumSeries]));
  state.SetItemsProcessed(state.iterations() * kNumFrames);
}
BENCHMARK(BM_Emissions)->Unit(benchmark::kMicrosecond);

void BM_RecognizeWithFlights(benchmark::State& state) {
  const RecognizerModel& model = *ShippedModel();
  const std::vector<FeatureSeries> inputs = MakeFeatures();
  // One flight in the middle of each series, as biomech would give it.
  const std::vector<Flight> flights = {{100, 130}};
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(RecognizeWithFlights(model, inputs[i++ % kNumSeries], flights));
  }
  state.SetItemsProcessed(state.iterations() * kNumFrames);
}
BENCHMARK(BM_RecognizeWithFlights)->Unit(benchmark::kMicrosecond);

void BM_RecognizeOffline(benchmark::State& state) {
  const RecognizerModel& model = *ShippedModel();
  const std::vector<FeatureSeries> inputs = MakeFeatures();
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(RecognizeOffline(model, inputs[i++ % kNumSeries]));
  state.SetItemsProcessed(state.iterations() * kNumFrames);
}
BENCHMARK(BM_RecognizeOffline)->Unit(benchmark::kMicrosecond);

void BM_OnlineUpdate(benchmark::State& state) {
  const RecognizerModel& model = *ShippedModel();
  const std::vector<FeatureSeries> inputs = MakeFeatures();
  OnlineRecognizer online(model, 60.0, static_cast<int>(state.range(0)));
  int f = 0;
  for (auto _ : state) {
    const FeatureSeries& s = inputs[(f / kNumFrames) % kNumSeries];
    benchmark::DoNotOptimize(online.Update(s.values.col(f % kNumFrames), s.valid[f % kNumFrames]));
    ++f;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OnlineUpdate)->Arg(6)->Arg(30)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace takeoff::recognize
BENCHMARK_MAIN();
