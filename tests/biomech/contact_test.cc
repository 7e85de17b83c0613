#include "takeoff/biomech/contact.h"

#include <gtest/gtest.h>

#include "takeoff/core/error.h"
#include "tests/biomech/synthetic_jump.h"

namespace takeoff {
namespace {

TEST(DetectFootContact, FeetDownWhileStandingAndUpInFlight) {
  testing::SyntheticSeriesSpec spec;
  spec.noise_m = 0.01;
  const auto synthetic = testing::MakeSyntheticSeries(spec);
  const FootContactSeries contact = DetectFootContact(synthetic.series, {});
  const auto& truth = synthetic.truth[0];
  ASSERT_EQ(contact.frames.size(), synthetic.series.samples.size());
  for (int f = 0; f < truth.takeoff_frame - 2; ++f) {
    ASSERT_TRUE(contact.frames[f].left && contact.frames[f].right) << f;
  }
  for (int f = truth.takeoff_frame + 3; f < truth.landing_frame - 2; ++f) {
    ASSERT_FALSE(contact.frames[f].any()) << f;
  }
  for (int f = truth.landing_frame + 3; f < synthetic.series.size(); ++f) {
    ASSERT_TRUE(contact.frames[f].any()) << f;
  }
}

TEST(DetectFootContact, LostFramesHaveNoContactState) {
  auto synthetic = testing::MakeSyntheticSeries({});
  testing::LoseFrame(&synthetic.series, 5);
  const FootContactSeries contact = DetectFootContact(synthetic.series, {});
  EXPECT_FALSE(contact.frames[5].valid);
  EXPECT_FALSE(contact.frames[5].any());
  EXPECT_TRUE(contact.frames[4].any());
  EXPECT_TRUE(contact.frames[6].any());
}

TEST(DetectFootContact, RejectsBadOptions) {
  FootContactOptions options;
  options.reference_quantile = 1.5;
  EXPECT_THROW(options.Check(), InvalidOptions);
  options = {};
  options.clearance_threshold_m = 0.0;
  EXPECT_THROW(DetectFootContact(BodySeries{}, options), InvalidOptions);
}

}  // namespace
}  // namespace takeoff
