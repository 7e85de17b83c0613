// Benchmarks of the body module: forward kinematics and projecting the
// clone-body surface (the tracker's per-particle work).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "takeoff/body/anthropometry.h"
#include "takeoff/body/clone_body.h"
#include "takeoff/body/kinematics.h"
#include "takeoff/body/mass_model.h"
#include "takeoff/body/projection.h"

namespace takeoff {
namespace {

// Poses cycled through so the cache does not flatter.
std::vector<Pose> RandomPoses(int n) {
  std::mt19937 rng(7);
  std::vector<Pose> poses;
  for (int i = 0; i < n; ++i) poses.push_back(SampleRandomPose(&rng, Eigen::Vector3d(0, 4.5, 1.0)));
  return poses;
}

const Skeleton& TheSkeleton() {
  static const Skeleton skeleton(DefaultDimensions(Athlete::Default(Sex::kFemale)));
  return skeleton;
}

// One pose -> 18 world_from_segment transforms.
void BM_ForwardKinematics(benchmark::State& state) {
  const Skeleton& skeleton = TheSkeleton();
  const std::vector<Pose> poses = RandomPoses(256);
  SegmentPoses world_from_segment;
  size_t i = 0;
  for (auto _ : state) {
    ForwardKinematics(skeleton, poses[i++ & 255], &world_from_segment);
    benchmark::DoNotOptimize(world_from_segment);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ForwardKinematics);

// Forward kinematics and the 17 keypoints.
void BM_Keypoints(benchmark::State& state) {
  const Skeleton& skeleton = TheSkeleton();
  const std::vector<Pose> poses = RandomPoses(256);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(KeypointsFromPose(skeleton, poses[i++ & 255]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Keypoints);

// Projects 1,000 clone-body surface points (all 18 segments' first points),
// given the segment poses; arg 1 = with distortion.
void BM_ProjectSurfacePoints(benchmark::State& state) {
  const Skeleton& skeleton = TheSkeleton();
  const CloneBody body(skeleton);
  CameraIntrinsics intrinsics;
  if (state.range(0) == 1) intrinsics.distortion = {-0.2, 0.05, 0.001, -0.002, 0.0};
  const Camera camera(intrinsics, CameraPose{1.1, -0.07, 0.0});
  const std::vector<Pose> poses = RandomPoses(64);
  std::vector<SegmentPoses> segment_poses;
  for (const Pose& pose : poses) segment_poses.push_back(ForwardKinematics(skeleton, pose));
  // 1,000 points: 55 or 56 per segment, contiguous per segment.
  constexpr int kPoints = 1000;
  std::vector<Eigen::Vector3d> points(kPoints);
  std::array<int, kNumSegments + 1> begin{};
  for (int s = 0; s < kNumSegments; ++s) {
    begin[s] = s * kPoints / kNumSegments;
    begin[s + 1] = (s + 1) * kPoints / kNumSegments;
    for (int k = begin[s]; k < begin[s + 1]; ++k) {
      points[k] = body.point(static_cast<Segment>(s), k - begin[s]).point_in_segment;
    }
  }
  std::vector<Eigen::Vector2d> pixels(kPoints);
  std::vector<uint8_t> visible(kPoints);
  size_t i = 0;
  for (auto _ : state) {
    const SegmentPoses& world_from_segment = segment_poses[i++ & 63];
    for (int s = 0; s < kNumSegments; ++s) {
      const size_t n = begin[s + 1] - begin[s];
      ProjectSegmentPoints(camera, world_from_segment[s],
                           std::span<const Eigen::Vector3d>(points.data() + begin[s], n),
                           std::span<Eigen::Vector2d>(pixels.data() + begin[s], n),
                           std::span<uint8_t>(visible.data() + begin[s], n));
    }
    benchmark::DoNotOptimize(pixels.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}
BENCHMARK(BM_ProjectSurfacePoints)->Arg(0)->Arg(1);

// Pixel and its 2x38 pose Jacobian for one surface point.
void BM_ProjectWithPoseJacobian(benchmark::State& state) {
  const Skeleton& skeleton = TheSkeleton();
  const Camera camera(CameraIntrinsics(), CameraPose{1.1, -0.07, 0.0});
  const std::vector<Pose> poses = RandomPoses(64);
  std::vector<SegmentPoses> segment_poses;
  for (const Pose& pose : poses) segment_poses.push_back(ForwardKinematics(skeleton, pose));
  Eigen::Vector2d pixel;
  PixelPoseJacobian jacobian;
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ & 63;
    ProjectBodyPointWithJacobian(camera, poses[k], segment_poses[k], Segment::kLeftHand,
                                 Eigen::Vector3d(0.01, 0.0, -0.05), &pixel, &jacobian);
    benchmark::DoNotOptimize(jacobian);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ProjectWithPoseJacobian);

// Whole-body COM and inertia tensor.
void BM_ComAndInertia(benchmark::State& state) {
  const Skeleton& skeleton = TheSkeleton();
  const MassModel model(Athlete::Default(Sex::kFemale), skeleton);
  const std::vector<Pose> poses = RandomPoses(64);
  std::vector<SegmentPoses> segment_poses;
  for (const Pose& pose : poses) segment_poses.push_back(ForwardKinematics(skeleton, pose));
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.InertiaAboutCom(segment_poses[i++ & 63]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ComAndInertia);

}  // namespace
}  // namespace takeoff

BENCHMARK_MAIN();
