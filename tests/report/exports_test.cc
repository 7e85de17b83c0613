// frames.csv, .trc and .bvh: named columns and header fields, round trips
// through the readers (report/trc.h, io/bvh.h), lost frames never invented.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "takeoff/core/error.h"
#include "takeoff/io/bvh.h"
#include "takeoff/report/bvh_export.h"
#include "takeoff/report/frames_csv.h"
#include "takeoff/report/trc.h"
#include "tests/report/synthetic_analysis.h"
#include "tests/testing/takeoff_program.h"

namespace takeoff::report {
namespace {

using testing::SyntheticAnalysis;
using testing::SyntheticAnalysisSpec;

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, sep);) cells.push_back(cell);
  if (!line.empty() && line.back() == sep) cells.emplace_back();
  return cells;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(FramesCsv, HasOneRowPerFrameAndNamedColumnsWithUnits) {
  const io::AnalysisFile analysis = SyntheticAnalysis();
  const std::vector<std::string> lines = Lines(FramesCsvText(analysis));
  ASSERT_EQ(lines.size(), analysis.frames.size() + 1);
  const std::vector<std::string> header = Split(lines[0], ',');
  EXPECT_EQ(header, FramesCsvColumns());
  for (const char* column : {"frame", "time_s", "status", "confidence", "phase", "com_z_m",
                             "com_z_vel_mps", "com_z_acc_mps2", "l_knee_flexion_deg",
                             "l_knee_flexion_vel_degps", "root_rotation_y_deg", "axis_alpha_deg"}) {
    EXPECT_NE(std::find(header.begin(), header.end(), column), header.end()) << column;
  }
  // 5 fixed columns and 25 motion-vector channels with two derivatives each.
  EXPECT_EQ(header.size(), 5u + 25u * 3u);
  for (size_t i = 1; i < lines.size(); ++i) {
    ASSERT_EQ(Split(lines[i], ',').size(), header.size()) << "row " << i;
  }
}

TEST(FramesCsv, VerticalComVelocityFollowsTheBallisticFlight) {
  const SyntheticAnalysisSpec spec;
  const io::AnalysisFile analysis = SyntheticAnalysis(spec);
  const std::vector<std::string> lines = Lines(FramesCsvText(analysis));
  const std::vector<std::string> header = Split(lines[0], ',');
  const size_t vel = std::find(header.begin(), header.end(), "com_z_vel_mps") - header.begin();
  const size_t acc = std::find(header.begin(), header.end(), "com_z_acc_mps2") - header.begin();
  const double t0 = spec.takeoff_frame / spec.fps;
  const double v0 = testing::kGravity * (spec.landing_frame - spec.takeoff_frame) / spec.fps / 2;
  // Mid-flight frames, far enough from the kinks at take-off and landing for the window (4 frames).
  for (int k = spec.takeoff_frame + 5; k <= spec.landing_frame - 5; ++k) {
    const std::vector<std::string> row = Split(lines[k + 1], ',');
    const double t = k / spec.fps;
    // The COM rotates with the somersault (0.1 m above the pelvis), so allow for that.
    EXPECT_NEAR(std::stod(row[vel]), v0 - testing::kGravity * (t - t0), 0.15) << "frame " << k;
    EXPECT_NEAR(std::stod(row[acc]), -testing::kGravity, 1.5) << "frame " << k;
  }
}

TEST(FramesCsv, LostFrameHasEmptyCellsAndNoDerivativeAcrossIt) {
  SyntheticAnalysisSpec spec;
  spec.lost_frames = {30};
  const std::vector<std::string> lines = Lines(FramesCsvText(SyntheticAnalysis(spec)));
  const std::vector<std::string> header = Split(lines[0], ',');
  const std::vector<std::string> lost = Split(lines[31], ',');
  EXPECT_EQ(lost[2], "lost");
  for (size_t c = 5; c < header.size(); ++c) EXPECT_EQ(lost[c], "") << header[c];
  const std::vector<std::string> tracked = Split(lines[11], ',');
  const size_t z = std::find(header.begin(), header.end(), "com_z_m") - header.begin();
  EXPECT_NEAR(std::stod(tracked[z]), testing::kStandingPelvisM + 0.1, 1e-6);
}

TEST(Trc, HeaderFieldsFollowOpenSim) {
  const io::AnalysisFile analysis = SyntheticAnalysis();
  const std::string text = TrcText(analysis, "keypoints.trc");
  const std::vector<std::string> lines = Lines(text);
  EXPECT_EQ(lines[0], "PathFileType\t4\t(X/Y/Z)\tkeypoints.trc");
  EXPECT_EQ(lines[1],
            "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame"
            "\tOrigNumFrames");
  const TrcFile trc = ParseTrc(text, "keypoints.trc");
  EXPECT_DOUBLE_EQ(trc.data_rate, 30.0);
  EXPECT_DOUBLE_EQ(trc.camera_rate, 30.0);
  EXPECT_EQ(trc.num_frames, 60);
  EXPECT_EQ(trc.num_markers, 17);
  EXPECT_EQ(trc.units, "m");
  EXPECT_EQ(trc.orig_data_start_frame, 1);
  EXPECT_EQ(trc.orig_num_frames, 60);
  ASSERT_EQ(trc.markers.size(), 17u);
  for (int m = 0; m < 17; ++m) EXPECT_EQ(trc.markers[m], io::kKeypointNames[m]);
  EXPECT_EQ(trc.frame_numbers.front(), 1);
  EXPECT_EQ(trc.frame_numbers.back(), 60);
  EXPECT_NEAR(trc.times_s[30], 1.0, 1e-9);
}

TEST(Trc, RoundTripKeepsEveryMarkerAndLeavesLostFramesEmpty) {
  SyntheticAnalysisSpec spec;
  spec.lost_frames = {7, 33};
  const io::AnalysisFile analysis = SyntheticAnalysis(spec);
  const TrcFile trc = ParseTrc(TrcText(analysis, "x.trc"), "x.trc");
  ASSERT_EQ(trc.positions.size(), analysis.frames.size());
  for (const io::FrameRecord& frame : analysis.frames) {
    const auto& row = trc.positions[frame.frame];
    if (!frame.keypoints_3d) {
      for (const auto& cell : row) EXPECT_FALSE(cell.has_value()) << "frame " << frame.frame;
      continue;
    }
    for (int m = 0; m < 17; ++m) {
      ASSERT_TRUE(row[m].has_value());
      const Eigen::Vector3d back = WorldFromOpenSim(*row[m]);
      ASSERT_LT((back - (*frame.keypoints_3d)[m]).norm(), 2e-6) << frame.frame << " " << m;
    }
  }
  // Y is up in OpenSim: the head is above the pelvis while standing.
  EXPECT_GT((*trc.positions[0][10]).y(), (*trc.positions[0][0]).y());
}

TEST(Trc, MalformedHeaderIsInputErrorNamingTheLine) {
  const std::string text = TrcText(SyntheticAnalysis(), "x.trc");
  std::string broken = text;
  broken.replace(broken.find("NumMarkers"), 10, "NumMarkerz");
  try {
    ParseTrc(broken, "bad.trc");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.trc:2"), std::string::npos) << e.what();
  }
}

// Joint positions of a BVH frame, by joint name, in the file's frame (metres).
std::map<std::string, Eigen::Vector3d> BvhPositions(const io::BvhMotion& bvh, int frame) {
  std::vector<Eigen::Isometry3d> world;
  io::BvhWorldTransforms(bvh, frame, &world);
  std::map<std::string, Eigen::Vector3d> positions;
  for (size_t j = 0; j < bvh.joints.size(); ++j)
    positions[bvh.joints[j].name] = world[j].translation();
  return positions;
}

TEST(BvhExport, RoundTripReproducesEveryKeypoint) {
  const io::AnalysisFile analysis = SyntheticAnalysis();
  io::BvhReadOptions read;
  read.metres_per_unit = 1.0;
  const io::BvhMotion bvh = io::ParseBvh(BvhText(analysis), "skeleton.bvh", read);
  EXPECT_TRUE(bvh.warnings.empty());
  ASSERT_EQ(bvh.num_frames, 60);
  EXPECT_NEAR(bvh.frame_time_s, 1.0 / 30.0, 1e-8);
  for (const io::FrameRecord& frame : analysis.frames) {
    const auto positions = BvhPositions(bvh, static_cast<int>(frame.frame));
    for (int m = 0; m < 17; ++m) {
      const std::string name(io::kKeypointNames[m]);
      ASSERT_TRUE(positions.count(name)) << name;
      const Eigen::Vector3d expected = OpenSimFromWorld((*frame.keypoints_3d)[m]);
      ASSERT_LT((positions.at(name) - expected).norm(), 1e-4)
          << "frame " << frame.frame << " " << name << ": " << positions.at(name).transpose()
          << " vs " << expected.transpose();
    }
  }
}

TEST(BvhExport, HeaderHasTheHierarchyChannelsAndMotionFields) {
  const std::string text = BvhText(SyntheticAnalysis());
  const std::vector<std::string> lines = Lines(text);
  EXPECT_EQ(lines[0], "HIERARCHY");
  EXPECT_EQ(lines[1], "ROOT pelvis");
  EXPECT_NE(text.find("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"),
            std::string::npos);
  EXPECT_NE(text.find("\nMOTION\nFrames: 60\nFrame Time: 0.03333333\n"), std::string::npos);
  io::BvhReadOptions read;
  read.metres_per_unit = 1.0;
  const io::BvhMotion bvh = io::ParseBvh(text, "skeleton.bvh", read);
  const std::vector<std::string> names = BvhExportJointNames();
  for (const std::string& name : names) EXPECT_GE(bvh.FindJoint(name), 0) << name;
  // 6 root channels and 3 for each other joint, one line of values per frame.
  EXPECT_EQ(bvh.num_channels, 6 + 3 * (static_cast<int>(names.size()) - 1));
  EXPECT_EQ(Split(lines.back(), ' ').size(), static_cast<size_t>(bvh.num_channels));
  // The leaves carry end sites.
  EXPECT_GE(bvh.FindJoint("head_end"), 0);
  EXPECT_GE(bvh.FindJoint("l_toe_end"), 0);
}

TEST(BvhExport, LostFrameRepeatsTheLastTrackedPose) {
  SyntheticAnalysisSpec spec;
  spec.lost_frames = {25, 26};
  const io::AnalysisFile analysis = SyntheticAnalysis(spec);
  io::BvhReadOptions read;
  read.metres_per_unit = 1.0;
  const io::BvhMotion bvh = io::ParseBvh(BvhText(analysis), "skeleton.bvh", read);
  const auto before = BvhPositions(bvh, 24);
  for (int k : {25, 26}) {
    const auto held = BvhPositions(bvh, k);
    for (const auto& [name, p] : before) EXPECT_LT((held.at(name) - p).norm(), 1e-9) << name;
  }
}

TEST(BvhExport, NoTrackedFrameIsInputError) {
  SyntheticAnalysisSpec spec;
  spec.num_frames = 3;
  spec.takeoff_frame = 1;
  spec.landing_frame = 2;
  spec.lost_frames = {0, 1, 2};
  EXPECT_THROW(BvhText(SyntheticAnalysis(spec)), InputError);
}

TEST(Exports, WritersReplaceFilesWhole) {
  testing::TempDir dir;
  const io::AnalysisFile analysis = SyntheticAnalysis();
  WriteTrc(dir.File("k.trc"), analysis);
  WriteBvh(dir.File("s.bvh"), analysis);
  WriteFramesCsv(dir.File("f.csv"), analysis);
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"f.csv", "k.trc", "s.bvh"}));
  const TrcFile trc = ParseTrc(testing::Slurp(dir.File("k.trc")), "k.trc");
  EXPECT_EQ(trc.file_name, "k.trc");
}

}  // namespace
}  // namespace takeoff::report
