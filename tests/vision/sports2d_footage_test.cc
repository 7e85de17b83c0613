// Real footage: the Sports2D demonstration clip (../shared/data/real/
// sports2d-demo, 1768x994, VP9, backlit): a man does jumping jacks on a box
// and a somersault off it onto the grass to its right, while a woman walks
// across in front of the box, below him.

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "takeoff/io/video_source.h"
#include "takeoff/vision/background.h"
#include "takeoff/vision/evidence.h"

namespace takeoff::vision {
namespace {

constexpr char kDemo[] = TAKEOFF_SOURCE_DIR "/../shared/data/real/sports2d-demo/demo.mp4";

TEST(RealFootage, FollowsTheAthleteThroughTheSomersaultWhileSomeoneWalksBelow) {
  if (!std::filesystem::exists(kDemo)) GTEST_SKIP() << kDemo << " missing";
  BackgroundLearner learner;
  {
    auto source = io::OpenVideo(kDemo);
    cv::Mat frame;
    while (source->Read(&frame, nullptr)) learner.Add(frame);
  }
  EvidenceExtractor extractor(learner.Learn());
  Evidence evidence;
  auto source = io::OpenVideo(kDemo);
  cv::Mat frame;
  // From frame 145 the woman is left of x = 700 px (she walks leftwards,
  // past the front of the box); the athlete is on the box top (x about 800)
  // and then flies and lands to its right.
  int frames = 0, followed = 0, other = 0, several = 0;
  double first_x = -1, last_x = -1;
  for (int k = 0; source->Read(&frame, nullptr); ++k) {
    extractor.Compute(frame, &evidence);
    if (k < 145) continue;
    ++frames;
    several += evidence.status.several_people ? 1 : 0;
    if (evidence.status.no_person) continue;
    const cv::Rect& box = evidence.status.athlete_box;
    const double x = box.x + box.width / 2.0;
    if (x > 740) {
      ++followed;
      if (first_x < 0) first_x = x;
      last_x = x;
    } else {
      ++other;
    }
  }
  ASSERT_GT(frames, 80);
  EXPECT_EQ(other, 0) << "frames in which the walking woman was taken for the athlete";
  EXPECT_GT(followed, frames * 4 / 5);  // the rest: no_person, never someone else
  EXPECT_GT(last_x - first_x, 500.0);   // he travelled right, off the box
  EXPECT_GT(several, frames / 2);       // the woman is in view: reported
}

}  // namespace
}  // namespace takeoff::vision
