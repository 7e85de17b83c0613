#include "takeoff/io/bvh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "takeoff/core/error.h"

namespace takeoff::io {
namespace {

// A two-joint chain: root with 6 channels (ZXY order), a child 1 unit above.
const char* kChain =
    "HIERARCHY\r\nROOT Hips\r\n{\r\n\tOFFSET 0 0 0\r\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\r\n"
    "\tJOINT Spine\r\n\t{\r\n\t\tOFFSET 0 1 0\r\n\t\tCHANNELS 3 Xrotation Yrotation Zrotation\r\n"
    "\t\tEnd Site\r\n\t\t{\r\n\t\t\tOFFSET 0 1 0\r\n\t\t}\r\n\t}\r\n}\r\n"
    "MOTION\r\nFrames: 3\r\nFrame Time: 0.01\r\n"
    "0 0 0 0 0 0 0 0 0\r\n"
    "1 2 3 90 0 0 0 0 0\r\n"
    "0 0 0 0 0 0 90 0 0\r\n";

TEST(ParseBvh, ReadsHierarchyChannelsAndFrames) {
  const BvhMotion motion = ParseBvh(kChain, "chain.bvh", BvhReadOptions{1.0});
  ASSERT_EQ(motion.joints.size(), 3u);
  EXPECT_EQ(motion.num_channels, 9);
  EXPECT_EQ(motion.num_frames, 3);
  EXPECT_DOUBLE_EQ(motion.frame_time_s, 0.01);
  EXPECT_EQ(motion.joints[1].parent, 0);
  EXPECT_TRUE(motion.joints[2].end_site);
  EXPECT_EQ(motion.FindJoint("Spine"), 1);
  EXPECT_TRUE(motion.warnings.empty());
}

TEST(BvhWorldTransforms, AppliesTranslationAndRotationInListedOrder) {
  const BvhMotion motion = ParseBvh(kChain, "chain.bvh", BvhReadOptions{1.0});
  std::vector<Eigen::Isometry3d> world;
  BvhWorldTransforms(motion, 1, &world);
  // Root at (1,2,3) turned 90 deg about Z: the child's +Y offset points along -X.
  EXPECT_TRUE(world[0].translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(world[1].translation().isApprox(Eigen::Vector3d(0, 2, 3), 1e-12));
  BvhWorldTransforms(motion, 2, &world);
  // Spine turned 90 deg about X: the end site's +Y offset points along +Z.
  EXPECT_TRUE(world[2].translation().isApprox(Eigen::Vector3d(0, 1, 1), 1e-12));
}

TEST(ParseBvh, TrustsTheDataWhenTheFrameCountDisagrees) {
  std::string text = kChain;
  text.replace(text.find("Frames: 3"), 9, "Frames: 5");
  const BvhMotion motion = ParseBvh(text, "chain.bvh", BvhReadOptions{1.0});
  EXPECT_EQ(motion.num_frames, 3);
  ASSERT_EQ(motion.warnings.size(), 1u);
  EXPECT_NE(motion.warnings[0].find("Frames: 5"), std::string::npos);
}

TEST(ParseBvh, DropsACutShortLastLine) {
  std::string text = kChain;
  text.resize(text.size() - 8);  // cut the last line short
  const BvhMotion motion = ParseBvh(text, "chain.bvh", BvhReadOptions{1.0});
  EXPECT_EQ(motion.num_frames, 2);
  EXPECT_FALSE(motion.warnings.empty());
}

TEST(ParseBvh, RejectsBadNumbersWithFileAndLine) {
  std::string text = kChain;
  text.replace(text.find("1 2 3 90"), 1, "x");
  try {
    ParseBvh(text, "chain.bvh");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("chain.bvh:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseBvh("", "empty.bvh"), InputError);
  EXPECT_THROW(ParseBvh("HIERARCHY\nROOT a\n{\n", "cut.bvh"), InputError);
  EXPECT_THROW(ReadBvh("/nonexistent/x.bvh"), InputError);
}

TEST(ReadBvh, ReadsTheCmuFilesInMetres) {
  const std::string path = "/usr/share/assimp/models/BVH/01_01.bvh";
  if (FILE* f = std::fopen(path.c_str(), "r")) {
    std::fclose(f);
  } else {
    GTEST_SKIP() << "assimp-testmodels not installed";
  }
  const BvhMotion motion = ReadBvh(path);
  EXPECT_NEAR(motion.metres_per_unit, 0.056444, 1e-9);
  EXPECT_NEAR(motion.frame_time_s, 1.0 / 120, 1e-5);
  EXPECT_GT(motion.num_frames, 2000);
  std::vector<Eigen::Isometry3d> world;
  BvhWorldTransforms(motion, 100, &world);
  // The hips of a standing adult are 0.8-1.1 m above the floor (Y up).
  EXPECT_GT(world[0].translation().y(), 0.7);
  EXPECT_LT(world[0].translation().y(), 1.3);
}

}  // namespace
}  // namespace takeoff::io
