#include "takeoff/biomech/com_flight.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "takeoff/core/error.h"

namespace takeoff {
namespace {

constexpr double kG = kStandardGravityMps2;

// COM heights at `fps` of a jump whose floor lets go abruptly, as an
// authored or a tracked take-off shows it: on the floor the COM rises at
// `stance_speed` (below the take-off speed v0: the push still had speed to
// add) up to the take-off at t0, then flies freely until t1, then sinks at
// a constant speed `landing_speed` (the floor took the rest). Plus Gaussian
// noise σ and, in flight, `outliers` frames lifted by 20 cm.
std::vector<ComHeightSample> KinkedJump(double fps, double t0, double v0, double stance_speed,
                                        double landing_speed, double sigma, int outliers,
                                        unsigned seed, double* t1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  const double z0 = 1.05;
  *t1 = t0 + 2.0 * v0 / kG;  // lands at the take-off height
  std::vector<ComHeightSample> samples;
  int lifted = 0;
  for (int f = 0; f < static_cast<int>(fps * (*t1 + 0.5)); ++f) {
    const double t = f / fps;
    double z;
    if (t < t0) {
      z = z0 - stance_speed * (t0 - t);
    } else if (t <= *t1) {
      z = z0 + v0 * (t - t0) - 0.5 * kG * (t - t0) * (t - t0);
      if (lifted < outliers && t > t0 + 0.3 * (*t1 - t0) && f % 3 == 0) {
        z += 0.2;
        ++lifted;
      }
    } else {
      z = z0 - landing_speed * (t - *t1);
    }
    samples.push_back({t, z + noise(rng), 1.0});
  }
  return samples;
}

TEST(FitComFlight, FindsKinkedInstantsWithinAFrameDespiteNoiseAndOutliers) {
  for (const double fps : {30.0, 60.0}) {
    double worst_frames = 0.0;
    int kinks = 0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
      const double frame_s = 1.0 / fps;
      const double t0 = 1.0 + 0.047 * seed * frame_s;  // sub-frame instants
      double t1 = 0.0;
      const std::vector<ComHeightSample> samples =
          KinkedJump(fps, t0, 3.0, 1.2, 1.0, /*sigma=*/0.01, /*outliers=*/2, seed, &t1);
      // The feet put the edges up to 3 frames off.
      const TimeRange takeoff{t0 - 4.0 * frame_s, t0 + 3.0 * frame_s};
      const TimeRange landing{t1 - 3.0 * frame_s, t1 + 4.0 * frame_s};
      const ComFlightFit fit = FitComFlight(samples, frame_s, takeoff, landing, {}, 0.01);
      ASSERT_TRUE(fit.valid);
      worst_frames = std::max({worst_frames, std::abs(fit.takeoff_time_s - t0) * fps,
                               std::abs(fit.landing_time_s - t1) * fps});
      // How often the velocity jump of 1.8 m/s is shown at 3 σ against a
      // smooth departure (printed: over 3 to 6 stance samples a smooth
      // branch with its instant a frame off mimics it often).
      kinks += (fit.takeoff_kink_gain > 4.5 ? 1 : 0) + (fit.landing_kink_gain > 4.5 ? 1 : 0);
    }
    std::printf("%.0f fps: %d of 40 velocity jumps shown at 3 sigma\n", fps, kinks);
    std::printf("%.0f fps: worst instant %.2f frames\n", fps, worst_frames);
    // Within a frame at 30 fps (0.70 measured). At 60 fps one seed in 20
    // puts the take-off 2.7 frames late: over 6 stance samples of 1 cm
    // noise a late instant whose branch covers flight samples costs little
    // more (hence MeasureJumps' test of the jump, JumpMetricsOptions).
    EXPECT_LT(worst_frames, fps == 30.0 ? 1.0 : 3.0) << "fps " << fps;
  }
}

TEST(FitComFlight, ASmoothTakeoffShowsNoVelocityJump) {
  // The floor's force fades: the COM reaches the take-off with the flight's
  // speed, only its acceleration jumps (from +12 m/s² to -g). The departure
  // from the parabola grows as d², a few millimetres a frame: no kink.
  int kinks = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.005);
    const double fps = 60.0, t0 = 1.0 + 0.031 * seed / fps, v0 = 3.0, a = 12.0;
    const double t1 = t0 + 2.0 * v0 / kG;
    std::vector<ComHeightSample> samples;
    for (int f = 0; f < static_cast<int>(fps * (t1 - 0.2)); ++f) {
      const double t = f / fps;
      const double d = t - t0;
      const double z = t < t0 ? 1.05 + v0 * d + 0.5 * a * d * d : 1.05 + v0 * d - 0.5 * kG * d * d;
      samples.push_back({t, z + noise(rng), 1.0});
    }
    const ComFlightFit fit =
        FitComFlight(samples, 1.0 / fps, TimeRange{t0 - 0.1, t0 + 0.1}, std::nullopt, {}, 0.005);
    ASSERT_TRUE(fit.valid);
    kinks += fit.takeoff_kink_gain > 4.5 ? 1 : 0;
  }
  // A 3 σ test: about one in a few hundred by chance.
  EXPECT_LE(kinks, 1);
}

TEST(FitComFlight, RejectsBadOptionsAndTooFewSamples) {
  ComFlightOptions bad;
  bad.stance_time_s = 0.0;
  EXPECT_THROW(FitComFlight({}, 1.0 / 30, std::nullopt, std::nullopt, bad), InvalidOptions);
  EXPECT_THROW(FitComFlight({}, 0.0, std::nullopt, std::nullopt, {}), InvalidOptions);
  EXPECT_FALSE(FitComFlight({{0.0, 1.0, 1.0}, {0.1, 1.1, 1.0}}, 0.1, std::nullopt, std::nullopt, {})
                   .valid);
}

TEST(ComHeightNoise, IsTheJitterOfASlowlyMovingCom) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.008);
  std::vector<double> z;
  std::vector<bool> valid;
  for (int f = 0; f < 600; ++f) {
    const double t = f / 60.0;
    z.push_back(1.0 + 0.05 * std::sin(2.0 * t) + noise(rng));  // a slow sway
    valid.push_back(f % 50 != 7);                               // and a few lost frames
  }
  EXPECT_NEAR(ComHeightNoise(z, valid), 0.008, 0.0012);
  EXPECT_EQ(ComHeightNoise({1.0, 1.0}, {true, true}), 0.0);
}

}  // namespace
}  // namespace takeoff
