// Benchmarks of the geom module: projecting points through a camera.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "takeoff/geom/camera.h"
#include "takeoff/geom/rotation.h"

namespace takeoff {
namespace {

std::vector<Eigen::Vector3d> RandomPointsInCamera(int n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> lateral(-0.4, 0.4);
  std::uniform_real_distribution<double> depth(2.0, 8.0);
  std::vector<Eigen::Vector3d> points(n);
  for (Eigen::Vector3d& p : points) {
    const double z = depth(rng);
    p = Eigen::Vector3d(lateral(rng) * z, lateral(rng) * z, z);
  }
  return points;
}

// Projects 1,000 camera-frame points; arg 0 = no distortion, 1 = distortion.
void BM_ProjectFromCamera(benchmark::State& state) {
  CameraIntrinsics intrinsics;
  if (state.range(0) == 1) intrinsics.distortion = {-0.2, 0.05, 0.001, -0.002, 0.0};
  const Camera camera(intrinsics, CameraPose{1.1, -0.07, 0.0});
  const std::vector<Eigen::Vector3d> points = RandomPointsInCamera(1000);
  std::vector<Eigen::Vector2d> pixels(points.size());
  for (auto _ : state) {
    for (size_t i = 0; i < points.size(); ++i) {
      pixels[i] = camera.ProjectFromCamera(points[i]).value_or(Eigen::Vector2d::Zero());
    }
    benchmark::DoNotOptimize(pixels.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK(BM_ProjectFromCamera)->Arg(0)->Arg(1);

// Projection with the 2x3 Jacobian.
void BM_ProjectWithJacobian(benchmark::State& state) {
  CameraIntrinsics intrinsics;
  intrinsics.distortion = {-0.2, 0.05, 0.001, -0.002, 0.0};
  const Camera camera(intrinsics, Rigid3d());
  const std::vector<Eigen::Vector3d> points = RandomPointsInCamera(1000);
  Eigen::Vector2d pixel;
  Eigen::Matrix<double, 2, 3> jacobian;
  for (auto _ : state) {
    for (const Eigen::Vector3d& p : points) {
      camera.ProjectFromCameraWithJacobian(p, &pixel, &jacobian);
      benchmark::DoNotOptimize(jacobian);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK(BM_ProjectWithJacobian);

// Back-projection with Newton undistortion.
void BM_BackProjectDistorted(benchmark::State& state) {
  CameraIntrinsics intrinsics;
  intrinsics.distortion = {-0.2, 0.05, 0.001, -0.002, 0.0};
  const Camera camera(intrinsics, Rigid3d());
  std::vector<Eigen::Vector2d> pixels;
  for (const Eigen::Vector3d& p : RandomPointsInCamera(1000)) pixels.push_back(*camera.ProjectFromCamera(p));
  for (auto _ : state) {
    for (const Eigen::Vector2d& pixel : pixels) benchmark::DoNotOptimize(camera.BackProject(pixel, 4.0));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(pixels.size()));
}
BENCHMARK(BM_BackProjectDistorted);

}  // namespace
}  // namespace takeoff

BENCHMARK_MAIN();
