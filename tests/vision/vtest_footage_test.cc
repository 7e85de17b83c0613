// Real footage: Debian's opencv-doc ships vtest.avi, a static camera watching
// pedestrians (768x576, 10 fps, real sensor noise and compression).

#include <gtest/gtest.h>

#include <filesystem>

#include "takeoff/io/video_source.h"
#include "takeoff/vision/background.h"
#include "takeoff/vision/evidence.h"

namespace takeoff::vision {
namespace {

constexpr char kVtest[] = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
constexpr int kFrames = 100;

TEST(RealFootage, FindsPedestriansAndReportsSeveralPeople) {
  if (!std::filesystem::exists(kVtest)) GTEST_SKIP() << kVtest << " missing (apt-get install opencv-doc)";
  std::vector<cv::Mat> frames;
  {
    auto source = io::OpenVideo(kVtest);
    cv::Mat frame;
    while (static_cast<int>(frames.size()) < kFrames && source->Read(&frame, nullptr)) {
      frames.push_back(frame.clone());
    }
  }
  ASSERT_EQ(static_cast<int>(frames.size()), kFrames);
  BackgroundLearner learner;
  for (const cv::Mat& frame : frames) learner.Add(frame);
  BackgroundSummary summary;
  EvidenceExtractor extractor(learner.Learn(&summary));
  EXPECT_GT(summary.stable_fraction, 0.5);
  Evidence evidence;
  int with_person = 0, with_several = 0, moving = 0;
  for (const cv::Mat& frame : frames) {
    extractor.Compute(frame, &evidence);
    with_person += evidence.status.no_person ? 0 : 1;
    with_several += evidence.status.several_people ? 1 : 0;
    moving += evidence.status.moving_camera ? 1 : 0;
    if (!evidence.status.no_person) {
      // A pedestrian, not half the picture.
      EXPECT_LT(evidence.status.foreground_fraction, 0.2f);
    }
  }
  EXPECT_GT(with_person, kFrames * 9 / 10);
  EXPECT_GT(with_several, kFrames / 2);
  EXPECT_LT(moving, kFrames / 20);
}

}  // namespace
}  // namespace takeoff::vision
