#include "takeoff/biomech/flight_depth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "takeoff/biomech/analysis.h"
#include "takeoff/biomech/contact.h"
#include "takeoff/core/error.h"
#include "takeoff/geom/camera.h"
#include "tests/biomech/synthetic_jump.h"

namespace takeoff {
namespace {

using testing::MakeSyntheticSeries;
using testing::SyntheticSeries;
using testing::SyntheticSeriesSpec;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

double AngleOf(const Eigen::Vector3d& v) { return std::atan2(v.z(), v.head<2>().norm()); }

// A camera 1.2 m above the floor looking slightly down at the synthetic
// athlete (who stands 4 m in front of it).
Camera TestCamera() {
  CameraIntrinsics intrinsics;
  intrinsics.image_width = 640;
  intrinsics.image_height = 480;
  intrinsics.fx = intrinsics.fy = 554.0;
  intrinsics.cx = 320.0;
  intrinsics.cy = 240.0;
  CameraPose pose;
  pose.height = 1.2;
  pose.pitch = -0.08;
  return Camera(intrinsics, pose);
}

// Moves every keypoint and the COM of `sample` along its camera ray by
// `drift_m` in world y (away from the camera for drift_m > 0): what a
// tracker that sees the image well but misjudges the depth produces.
void DriftInDepth(const Eigen::Vector3d& centre, double drift_m, BodySample* sample) {
  auto move = [&](Eigen::Vector3d* p) {
    const std::optional<Eigen::Vector3d> moved = OnRayAtDepth(centre, *p, p->y() + drift_m);
    ASSERT_TRUE(moved.has_value());
    *p = *moved;
  };
  for (Eigen::Vector3d& k : sample->keypoints_in_world) move(&k);
  move(&sample->com_in_world);
}

// The synthetic jump with tracker-like depth error in flight: the whole body
// drifts along its camera rays by a bump that is zero at the take-off and
// the landing and peaks late in the flight at `peak_m` (asymmetric, so a
// straight line fitted to the drifted depth gets the wrong slope).
// The jump moves across the image (world x) unless `depth_speed_mps`, its
// take-off velocity along world y, says otherwise.
SyntheticSeries DriftedJump(double noise_m, unsigned seed, double peak_m,
                            double depth_speed_mps = 0.0) {
  SyntheticSeriesSpec spec;
  spec.noise_m = noise_m;
  spec.seed = seed;
  spec.jumps[0].stand_before_s = 0.5 + 0.013 * seed;
  spec.jumps[0].takeoff_velocity_mps = Eigen::Vector3d(0.8, depth_speed_mps, 2.8);
  SyntheticSeries synthetic = MakeSyntheticSeries(spec);
  const auto& truth = synthetic.truth[0];
  const Eigen::Vector3d centre = TestCamera().world_from_camera().translation;
  for (BodySample& s : synthetic.series.samples) {
    const double u = (s.time_s - truth.takeoff_time_s) / truth.flight_time_s;
    if (u <= 0.0 || u >= 1.0) continue;
    // u² (1 − u), scaled to peak at 1 (at u = 2/3).
    DriftInDepth(centre, peak_m * u * u * (1.0 - u) * 27.0 / 4.0, &s);
  }
  return synthetic;
}

JumpAnalysisOptions WithCamera() {
  JumpAnalysisOptions options;
  options.metrics.camera_centre_m = TestCamera().world_from_camera().translation;
  return options;
}

TEST(OnRayAtDepth, KeepsThePixelAndReachesTheDepth) {
  const Camera camera = TestCamera();
  const Eigen::Vector3d centre = camera.world_from_camera().translation;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-1.5, 1.5), y(1.5, 8.0), z(0.0, 2.5);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d point(x(rng), y(rng), z(rng));
    const double target = y(rng);
    const std::optional<Eigen::Vector3d> moved = OnRayAtDepth(centre, point, target);
    ASSERT_TRUE(moved.has_value());
    ASSERT_NEAR(moved->y(), target, 1e-12);
    const std::optional<Eigen::Vector2d> before = camera.Project(point);
    const std::optional<Eigen::Vector2d> after = camera.Project(*moved);
    ASSERT_TRUE(before && after);
    ASSERT_LT((*before - *after).norm(), 1e-9) << "trial " << trial;
  }
}

TEST(OnRayAtDepth, RefusesPointsBesideOrBehindTheCamera) {
  const Eigen::Vector3d centre(0.0, 0.0, 1.2);
  EXPECT_FALSE(OnRayAtDepth(centre, Eigen::Vector3d(0.5, -1.0, 1.0), 3.0).has_value());
  EXPECT_FALSE(OnRayAtDepth(centre, Eigen::Vector3d(0.5, 0.05, 1.0), 3.0).has_value());
  EXPECT_FALSE(OnRayAtDepth(centre, Eigen::Vector3d(0.5, 3.0, 1.0), -2.0).has_value());
}

TEST(StanceDepthLine, IsTheMedianStanceDepthAtEachEnd) {
  SyntheticSeriesSpec spec;
  spec.noise_m = 0.005;
  const SyntheticSeries synthetic = MakeSyntheticSeries(spec);
  const auto& truth = synthetic.truth[0];
  const FootContactSeries contact = DetectFootContact(synthetic.series, {});
  const StanceDepthOptions options;
  const std::optional<DepthLine> line =
      StanceDepthLine(synthetic.series, contact, truth.takeoff_time_s, truth.landing_time_s, 0,
                      synthetic.series.size() - 1, options);
  ASSERT_TRUE(line.has_value());
  EXPECT_GE(line->num_takeoff_frames, 2);
  EXPECT_GE(line->num_landing_frames, 2);
  // The synthetic COM pushes forward over half the push: the stance medians
  // sit behind the take-off point and beyond the landing point by at most
  // the push's travel.
  const double travel_m =
      std::abs(truth.takeoff_velocity_mps.y()) * spec.jumps[0].push_s;
  const Eigen::Vector3d takeoff_com =
      synthetic.series.samples[truth.takeoff_frame].com_in_world;
  EXPECT_LT(std::abs(line->takeoff_y_m - takeoff_com.y()), travel_m + 0.01);
  EXPECT_NEAR(line->At(truth.takeoff_time_s), line->takeoff_y_m, 1e-12);
  EXPECT_NEAR(line->At(truth.landing_time_s), line->landing_y_m, 1e-12);
  // No stance frames at an end: no line.
  StanceDepthOptions strict = options;
  strict.min_frames = 10000;
  EXPECT_FALSE(StanceDepthLine(synthetic.series, contact, truth.takeoff_time_s,
                               truth.landing_time_s, 0, synthetic.series.size() - 1, strict)
                   .has_value());
  EXPECT_FALSE(StanceDepthLine(synthetic.series, contact, truth.landing_time_s,
                               truth.takeoff_time_s, 0, synthetic.series.size() - 1, options)
                   .has_value());
  StanceDepthOptions bad = options;
  bad.window_s = 0.0;
  EXPECT_THROW(StanceDepthLine(synthetic.series, contact, truth.takeoff_time_s,
                               truth.landing_time_s, 0, synthetic.series.size() - 1, bad),
               InvalidOptions);
}

// The tracker's failure this module answers: the image is right, the depth
// drifts in flight. Without the camera the drift becomes horizontal
// velocity; with it the flight's depth comes from the stance.
TEST(MeasureJumps, RecoversABallisticComWhoseDepthDriftsInFlight) {
  double worst_without_m = 0.0, worst_distance_m = 0.0, worst_speed = 0.0, worst_angle_deg = 0.0,
         worst_height_m = 0.0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const SyntheticSeries synthetic = DriftedJump(0.005, seed, 0.4);
    const auto& truth = synthetic.truth[0];
    const JumpAnalysis without = AnalyzeJumps(synthetic.series, {});
    const JumpAnalysis with = AnalyzeJumps(synthetic.series, WithCamera());
    ASSERT_EQ(without.jumps.size(), 1u) << "seed " << seed << ": " << without.message;
    ASSERT_EQ(with.jumps.size(), 1u) << "seed " << seed << ": " << with.message;
    const JumpMetrics& m = with.jumps[0];
    worst_without_m =
        std::max(worst_without_m, std::abs(without.jumps[0].distance_m - truth.distance_m));
    worst_distance_m = std::max(worst_distance_m, std::abs(m.distance_m - truth.distance_m));
    worst_speed = std::max(worst_speed, std::abs(m.takeoff_speed_mps -
                                                 truth.takeoff_velocity_mps.norm()) /
                                            truth.takeoff_velocity_mps.norm());
    worst_angle_deg = std::max(
        worst_angle_deg,
        std::abs(m.takeoff_angle_rad - AngleOf(truth.takeoff_velocity_mps)) * kRadToDeg);
    worst_height_m = std::max(worst_height_m, std::abs(m.height_m - truth.height_m));
  }
  std::printf(
      "drift 0.4 m: distance off %.3f m without the camera; with it distance %.4f m, "
      "speed %.2f %%, angle %.2f deg, height %.4f m (worst of 10)\n",
      worst_without_m, worst_distance_m, 100.0 * worst_speed, worst_angle_deg, worst_height_m);
  EXPECT_GT(worst_without_m, 0.10);  // the drift matters without the camera
  EXPECT_LT(worst_distance_m, 0.03);
  EXPECT_LT(worst_speed, 0.02);
  EXPECT_LT(worst_angle_deg, 1.0);
  EXPECT_LT(worst_height_m, 0.015);
}

// The known limit: a stance that moves along the viewing direction (the
// push and the landing carry the COM in depth) puts the stance medians
// behind the take-off and beyond the landing, by at most the COM's travel
// in depth over the push and the absorption. Still better than the drift.
TEST(MeasureJumps, DepthFromAStanceThatMovesInDepthIsOffByAtMostItsTravel) {
  constexpr double kDepthSpeedMps = 0.6;
  const testing::SyntheticJumpSpec jump;
  const double travel_m = 0.5 * kDepthSpeedMps * (jump.push_s + jump.absorb_s);
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const SyntheticSeries synthetic = DriftedJump(0.005, seed, 0.4, kDepthSpeedMps);
    const auto& truth = synthetic.truth[0];
    const JumpAnalysis without = AnalyzeJumps(synthetic.series, {});
    const JumpAnalysis with = AnalyzeJumps(synthetic.series, WithCamera());
    ASSERT_EQ(without.jumps.size(), 1u) << "seed " << seed;
    ASSERT_EQ(with.jumps.size(), 1u) << "seed " << seed;
    const double error_m = std::abs(with.jumps[0].distance_m - truth.distance_m);
    EXPECT_LT(error_m, travel_m) << "seed " << seed;
    EXPECT_LT(error_m, std::abs(without.jumps[0].distance_m - truth.distance_m))
        << "seed " << seed;
  }
}

// A flight whose 3D is right is measured as before: exactly, for exact
// poses (which never take the camera's path), and within the noise, for
// noisy ones.
TEST(MeasureJumps, ACameraChangesNothingWhereTheDepthIsRight) {
  {
    const SyntheticSeries synthetic = MakeSyntheticSeries({});
    const JumpAnalysis without = AnalyzeJumps(synthetic.series, {});
    const JumpAnalysis with = AnalyzeJumps(synthetic.series, WithCamera());
    ASSERT_EQ(without.jumps.size(), 1u);
    ASSERT_EQ(with.jumps.size(), 1u);
    EXPECT_EQ(with.jumps[0].takeoff_velocity_mps, without.jumps[0].takeoff_velocity_mps);
    EXPECT_EQ(with.jumps[0].distance_m, without.jumps[0].distance_m);
    EXPECT_EQ(with.jumps[0].height_m, without.jumps[0].height_m);
    EXPECT_EQ(with.jumps[0].flight_time_s, without.jumps[0].flight_time_s);
  }
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const SyntheticSeries synthetic = DriftedJump(0.005, seed, 0.0);
    const auto& truth = synthetic.truth[0];
    const JumpAnalysis without = AnalyzeJumps(synthetic.series, {});
    const JumpAnalysis with = AnalyzeJumps(synthetic.series, WithCamera());
    ASSERT_EQ(without.jumps.size(), 1u) << "seed " << seed;
    ASSERT_EQ(with.jumps.size(), 1u) << "seed " << seed;
    const JumpMetrics& a = without.jumps[0];
    const JumpMetrics& b = with.jumps[0];
    EXPECT_EQ(a.takeoff_time_s, b.takeoff_time_s) << "seed " << seed;
    EXPECT_EQ(a.landing_time_s, b.landing_time_s) << "seed " << seed;
    // The tolerances of StaysWithinToleranceWithNoise at 5 mm.
    EXPECT_LT(std::abs(b.distance_m - truth.distance_m), 0.018) << "seed " << seed;
    EXPECT_LT((b.takeoff_velocity_mps - truth.takeoff_velocity_mps).norm(), 0.095)
        << "seed " << seed;
    EXPECT_LT(std::abs(b.height_m - truth.height_m), 0.012) << "seed " << seed;
    EXPECT_LT(std::abs(b.distance_m - a.distance_m), 0.02) << "seed " << seed;
  }
}

}  // namespace
}  // namespace takeoff
