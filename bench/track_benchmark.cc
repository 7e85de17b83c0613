// Benchmarks of the tracker's hot path: scoring one pose, the local fit, and
// one particle-filter frame (prediction, annealed partitioned layers, local
// fit, smoothing record) against the model's own silhouette of a moving
// athlete, with 1 and 2 threads and several particle counts. Each also
// counts heap allocations per iteration (`allocs_per_frame`, the design
// wants 0; bench/allocation_counter.h).

#include <benchmark/benchmark.h>

#include <cmath>

#include <opencv2/core.hpp>

#include "bench/allocation_counter.h"
#include "takeoff/body/anthropometry.h"
#include "takeoff/track/particle_filter.h"
#include "takeoff/track/pose_space.h"

namespace takeoff::track {
namespace {

struct Scene {
  Skeleton skeleton{DefaultDimensions(Athlete::Default(Sex::kFemale))};
  BodySolids solids = MakeBodySolids(skeleton, DefaultSegmentShapes(skeleton));
  Camera camera;
  PoseScorer scorer;
  std::vector<vision::Evidence> frames;

  explicit Scene(int num_frames)
      : camera(MakeCamera()), scorer(skeleton, solids, camera, ScoringOptions()), frames(num_frames) {
    for (int k = 0; k < num_frames; ++k) {
      cv::Mat mask = cv::Mat::zeros(240, 320, CV_8UC1);
      SegmentPoses segments;
      ForwardKinematics(skeleton, PoseAt(k), &segments);
      ImageCapsules capsules;
      ProjectSolids(camera, solids, segments, &capsules);
      DrawCapsules(capsules, &mask);
      vision::ReplaceSilhouette(mask, &frames[k]);
    }
  }
  static Camera MakeCamera() {
    CameraIntrinsics intrinsics;  // 320x240, fx 277
    CameraPose pose;
    pose.height = 1.0;
    pose.pitch = -0.05;
    return Camera(intrinsics, pose);
  }
  Pose PoseAt(int k) const {
    const double t = k / 30.0;
    Pose pose = StandingPose(skeleton, 0.5 * t, 4.5);
    pose.root_rotation = Eigen::Vector3d(0, 0, M_PI / 2);
    pose.angle(Dof::kLeftShoulderFlexion) = 0.5 + t;
    pose.angle(Dof::kRightHipFlexion) = 0.4 * std::sin(4 * t);
    pose.angle(Dof::kRightKneeFlexion) = 0.6 * std::sin(4 * t) + 0.6;
    return pose;
  }
};

void BM_ScorePose(benchmark::State& state) {
  const Scene scene(1);
  FrameTarget target;
  target.Prepare(scene.frames[0], 160);
  const Pose pose = scene.PoseAt(0);
  const long before = bench::HeapAllocations();
  for (auto _ : state) benchmark::DoNotOptimize(scene.scorer.Cost(pose, target, MotionPrior()));
  if constexpr (bench::kCountsAllocations) {
    state.counters["allocs_per_frame"] =
        static_cast<double>(bench::HeapAllocations() - before) / static_cast<double>(state.iterations());
  }
}
BENCHMARK(BM_ScorePose)->Unit(benchmark::kMicrosecond);

void BM_LocalFit(benchmark::State& state) {
  const Scene scene(1);
  FrameTarget target;
  target.Prepare(scene.frames[0], 160);
  LocalFitWorkspace workspace;
  const LocalFitOptions options;
  PoseVector step = PoseVector::Zero();
  step[0] = 0.05;
  step[kJointIndex + static_cast<int>(Dof::kLeftShoulderFlexion)] = 0.3;
  const Pose start = ApplyStep(scene.PoseAt(0), step);
  const long before = bench::HeapAllocations();
  for (auto _ : state) {
    Pose pose = start;
    benchmark::DoNotOptimize(LocalFit(scene.scorer, target, MotionPrior(), options, &workspace, &pose));
  }
  if constexpr (bench::kCountsAllocations) {
    state.counters["allocs_per_frame"] =
        static_cast<double>(bench::HeapAllocations() - before) / static_cast<double>(state.iterations());
  }
}
BENCHMARK(BM_LocalFit)->Unit(benchmark::kMillisecond);

// One frame of the filter: args (particles, threads).
void BM_FilterFrame(benchmark::State& state) {
  const int num_frames = 60;
  const Scene scene(num_frames);
  ParticleFilterOptions options;
  options.num_particles = static_cast<int>(state.range(0));
  options.num_threads = static_cast<int>(state.range(1));
  ParticleFilter filter(scene.scorer, options, 30.0);
  filter.Reset(scene.PoseAt(0));
  FrameTarget target;
  int64_t frame = 0;
  for (; frame < 8; ++frame) {  // warm up: buffers, thread pool
    target.Prepare(scene.frames[frame % num_frames], 160);
    filter.Step(frame, target);
  }
  const long before = bench::HeapAllocations();
  for (auto _ : state) {
    target.Prepare(scene.frames[frame % num_frames], 160);
    filter.Step(frame++, target);
    benchmark::DoNotOptimize(filter.best_pose());
  }
  if constexpr (bench::kCountsAllocations) {
    state.counters["allocs_per_frame"] =
        static_cast<double>(bench::HeapAllocations() - before) / static_cast<double>(state.iterations());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FilterFrame)
    ->Args({30, 1})->Args({120, 1})->Args({120, 2})->Args({240, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace takeoff::track

BENCHMARK_MAIN();
