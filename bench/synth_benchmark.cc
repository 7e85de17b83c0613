// Render speed of the synthetic-clip renderer (frames per second on one
// core), at both image sizes, with and without motion blur.

#include <benchmark/benchmark.h>

#include <random>

#include "takeoff/body/anthropometry.h"
#include "takeoff/body/mass_model.h"
#include "takeoff/synth/body_mesh.h"
#include "takeoff/synth/renderer.h"
#include "takeoff/synth/skill_motion.h"

namespace takeoff::synth {
namespace {

void BM_RenderFrame(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int height = width * 3 / 4;
  const int blur_samples = static_cast<int>(state.range(1));
  std::mt19937 rng(3);
  const Athlete athlete = Athlete::Default(Sex::kFemale);
  const Skeleton skeleton(DefaultDimensions(athlete));
  const MassModel masses(athlete, skeleton);
  SkillParameters parameters = SampleSkillParameters(io::Skill::kBackTuckSalto, &rng);
  parameters.facing = -M_PI / 2;
  parameters.start_xy = Eigen::Vector2d(0, 5);
  const SkillMotion motion(parameters, skeleton, masses);
  CameraIntrinsics intrinsics;
  intrinsics.image_width = width;
  intrinsics.image_height = height;
  intrinsics.fx = intrinsics.fy = 0.9 * width;
  intrinsics.cx = width / 2.0;
  intrinsics.cy = height / 2.0;
  const Camera camera(intrinsics, CameraPose{1.2, -0.05, 0.0});
  const Room room = SampleRoom(&rng, 5.0);
  const BodyMesh mesh(skeleton, SampleOutfit(&rng, room.wall));
  SceneRenderer renderer(camera, room, mesh, skeleton, 2.0, 7);
  // Poses of the whole clip, built outside the timed loop and cycled.
  const int frames = static_cast<int>(motion.duration() * 30);
  std::vector<std::vector<Pose>> samples(frames, std::vector<Pose>(blur_samples));
  for (int k = 0; k < frames; ++k) {
    for (int s = 0; s < blur_samples; ++s) samples[k][s] = motion.PoseAt(k / 30.0 + s * 0.005);
  }
  cv::Mat bgr, mask;
  int k = 0;
  for (auto _ : state) {
    renderer.Render(samples[k], blur_samples / 2, &bgr, &mask);
    benchmark::DoNotOptimize(bgr.data);
    k = (k + 1) % frames;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame)->Args({320, 1})->Args({320, 3})->Args({640, 1})->Args({640, 3})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace takeoff::synth

BENCHMARK_MAIN();
