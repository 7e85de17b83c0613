#include "takeoff/io/names.h"

#include <gtest/gtest.h>

namespace takeoff::io {
namespace {

TEST(Names, KeypointsFollowFormatsOrder) {
  EXPECT_EQ(kKeypointNames.front(), "pelvis");
  EXPECT_EQ(kKeypointNames[10], "head");
  EXPECT_EQ(kKeypointNames.back(), "r_wrist");
  for (int i = 0; i < kNumKeypoints; ++i) {
    ASSERT_EQ(KeypointIndex(kKeypointNames[static_cast<size_t>(i)]), i);
  }
  EXPECT_EQ(KeypointIndex("nose"), std::nullopt);
}

TEST(Names, EnumsRoundTripThroughNames) {
  EXPECT_EQ(PhaseName(Phase::kFlight), "flight");
  EXPECT_EQ(ParsePhase("crouch"), Phase::kCrouch);
  EXPECT_EQ(SkillName(Skill::kSplitLeap), "split_leap");
  EXPECT_EQ(ParseSkill("unknown"), Skill::kUnknown);
  EXPECT_EQ(ParseSkill("salto"), std::nullopt);
  EXPECT_EQ(ParseSex("male"), Sex::kMale);
  EXPECT_EQ(kPhaseNames.size(), 7u);
  EXPECT_EQ(kSkillNames.size(), 10u);
}

}  // namespace
}  // namespace takeoff::io
