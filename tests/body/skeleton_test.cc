#include "takeoff/body/skeleton.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>

namespace takeoff {
namespace {

TEST(DofTable, IsConsistentWithTheSegmentTable) {
  std::set<std::string_view> names;
  int next_dof = 0;
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentInfo& info = kSegmentTable[s];
    if (s > 0) {
      ASSERT_LT(static_cast<int>(info.parent), s) << info.name;
    }
    ASSERT_EQ(info.first_dof, next_dof) << info.name;
    for (int k = 0; k < info.num_dofs; ++k) {
      ASSERT_EQ(static_cast<int>(kDofTable[next_dof + k].segment), s) << info.name;
    }
    next_dof += info.num_dofs;
  }
  EXPECT_EQ(next_dof, kNumJointDofs);
  EXPECT_EQ(kNumSegments, 18);
  EXPECT_EQ(kNumJointDofs, 32);
  EXPECT_EQ(kNumPoseDofs, 38);
  for (const DofInfo& dof : kDofTable) {
    EXPECT_TRUE(names.insert(dof.name).second) << dof.name;
    EXPECT_LT(dof.min, dof.max) << dof.name;
    EXPECT_LE(dof.min, 0.0) << dof.name << ": the zero pose must be within the limits";
    EXPECT_GE(dof.max, 0.0) << dof.name;
    EXPECT_GE(dof.equilibrium, dof.min) << dof.name;
    EXPECT_LE(dof.equilibrium, dof.max) << dof.name;
    EXPECT_GT(dof.spread, 0.0) << dof.name;
  }
}

TEST(DofTable, LeftAndRightMirror) {
  for (int i = 0; i < kNumJointDofs; ++i) {
    const std::string name(kDofTable[i].name);
    if (name.rfind("l_", 0) != 0) continue;
    const std::string mirror = "r_" + name.substr(2);
    int j = 0;
    while (j < kNumJointDofs && kDofTable[j].name != mirror) ++j;
    ASSERT_LT(j, kNumJointDofs) << mirror;
    EXPECT_EQ(kDofTable[i].min, kDofTable[j].min) << name;
    EXPECT_EQ(kDofTable[i].max, kDofTable[j].max) << name;
    EXPECT_EQ(kDofTable[i].equilibrium, kDofTable[j].equilibrium) << name;
    EXPECT_EQ(kDofTable[i].spread, kDofTable[j].spread) << name;
  }
}

TEST(DofTable, MatchesDocsBodyModel) {
  std::ifstream file(TAKEOFF_SOURCE_DIR "/docs/body_model.md");
  ASSERT_TRUE(file.good());
  std::stringstream text;
  text << file.rdbuf();
  const std::string doc = text.str();
  const char* axis_names[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  auto deg = [](double radians) { return std::to_string(std::lround(RadToDeg(radians))); };
  for (int i = 0; i < kNumJointDofs; ++i) {
    const DofInfo& d = kDofTable[i];
    const std::string row = "| " + std::to_string(i) + " | " + std::string(d.name) + " | " +
                            std::string(GetSegmentInfo(d.segment).name) + " | " +
                            axis_names[static_cast<int>(d.axis)] + " | " + deg(d.min) + " | " +
                            deg(d.max) + " | " + deg(d.equilibrium) + " | " + deg(d.spread) + " |";
    EXPECT_NE(doc.find(row), std::string::npos) << "docs/body_model.md lacks the row\n" << row;
  }
}

TEST(ClampToLimits, EnforcesEveryLimit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> wild(-7.0, 7.0);
  for (int trial = 0; trial < 1000; ++trial) {
    Pose pose;
    for (int i = 0; i < kNumJointDofs; ++i) pose.joint_angles[i] = wild(rng);
    const Pose before = pose;
    ClampToLimits(&pose);
    ASSERT_TRUE(WithinLimits(pose));
    for (int i = 0; i < kNumJointDofs; ++i) {
      const double q = before.joint_angles[i];
      if (q >= kDofTable[i].min && q <= kDofTable[i].max) {
        ASSERT_EQ(pose.joint_angles[i], q);
      } else {
        ASSERT_TRUE(pose.joint_angles[i] == kDofTable[i].min || pose.joint_angles[i] == kDofTable[i].max);
      }
    }
  }
}

TEST(SampleRandomPose, StaysWithinLimits) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 1000; ++trial) {
    const Pose pose = SampleRandomPose(&rng, Eigen::Vector3d(0, 4, 1));
    ASSERT_TRUE(WithinLimits(pose));
    ASSERT_LE(pose.root_rotation.norm(), M_PI + 1e-12);
  }
}

TEST(Pose, RoundTripsThroughVector) {
  std::mt19937 rng(13);
  const Pose pose = SampleRandomPose(&rng, Eigen::Vector3d(1, 2, 3));
  const Pose back = Pose::FromVector(pose.ToVector());
  EXPECT_EQ(back.root_position, pose.root_position);
  EXPECT_EQ(back.root_rotation, pose.root_rotation);
  EXPECT_EQ(back.joint_angles, pose.joint_angles);
  EXPECT_EQ(pose.ToVector()[kNumRootDofs + static_cast<int>(Dof::kLeftKneeFlexion)],
            pose.angle(Dof::kLeftKneeFlexion));
}

}  // namespace
}  // namespace takeoff
