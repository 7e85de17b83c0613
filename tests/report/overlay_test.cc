// The overlay picture: its size at small and large videos, the body drawn
// where the camera sees it, nothing drawn for a lost frame, bad frames refused.

#include "takeoff/report/overlay.h"

#include <gtest/gtest.h>

#include "takeoff/core/error.h"
#include "tests/report/synthetic_analysis.h"

namespace takeoff::report {
namespace {

using testing::SyntheticAnalysis;
using testing::SyntheticAnalysisSpec;

cv::Mat Grey(int width, int height) {
  return cv::Mat(height, width, CV_8UC3, cv::Scalar(100, 100, 100));
}

double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar m = cv::mean(diff);
  return (m[0] + m[1] + m[2]) / 3.0;
}

TEST(OverlayRenderer, SmallVideoIsScaledUpAndGetsAPanel) {
  const io::AnalysisFile a = SyntheticAnalysis();
  const OverlayRenderer renderer(CameraOf(a.camera), 320, 240, 30.0);
  EXPECT_EQ(renderer.output_height(), 480);
  EXPECT_EQ(renderer.view_width(), 640);
  EXPECT_EQ(renderer.output_width(), 640 + 240);
}

TEST(OverlayRenderer, FullHdStaysFullHd) {
  SyntheticAnalysisSpec spec;
  spec.video_width = 1920;
  spec.video_height = 1080;
  const io::AnalysisFile a = SyntheticAnalysis(spec);
  OverlayRenderer renderer(CameraOf(a.camera), 1920, 1080, 30.0);
  EXPECT_EQ(renderer.output_height(), 1080);
  EXPECT_EQ(renderer.view_width(), 1920);
  cv::Mat out;
  renderer.Draw(0, Grey(1920, 1080), &a.frames[0], &a.jumps[0], 1, &out);
  EXPECT_EQ(out.rows, 1080);
  EXPECT_EQ(out.cols, renderer.output_width());
}

TEST(OverlayRenderer, DrawsTheBodyWhereTheCameraSeesIt) {
  const io::AnalysisFile a = SyntheticAnalysis();
  const Camera camera = CameraOf(a.camera);
  OverlayRenderer renderer(camera, 320, 240, 30.0);
  cv::Mat out;
  const io::FrameRecord& frame = a.frames[5];
  renderer.Draw(5, Grey(320, 240), &frame, nullptr, 0, &out);
  // The middle of the left thigh, in output pixels (scale 2), is painted.
  const Eigen::Vector3d thigh = 0.5 * ((*frame.keypoints_3d)[1] + (*frame.keypoints_3d)[2]);
  const Eigen::Vector2d px = *camera.Project(thigh) * 2.0;
  const cv::Vec3b painted = out.at<cv::Vec3b>(static_cast<int>(px.y()), static_cast<int>(px.x()));
  EXPECT_NE(painted, cv::Vec3b(100, 100, 100));
  // A corner far from the athlete and the text boxes is the video, untouched.
  EXPECT_EQ(out.at<cv::Vec3b>(240, 630), cv::Vec3b(100, 100, 100));
}

TEST(OverlayRenderer, LostFrameDrawsNoBody) {
  SyntheticAnalysisSpec spec;
  spec.lost_frames = {6};
  const io::AnalysisFile a = SyntheticAnalysis(spec);
  const Camera camera = CameraOf(a.camera);
  OverlayRenderer tracked(camera, 320, 240, 30.0), lost(camera, 320, 240, 30.0);
  cv::Mat with_body, without_body;
  tracked.Draw(5, Grey(320, 240), &a.frames[5], nullptr, 0, &with_body);
  lost.Draw(6, Grey(320, 240), &a.frames[6], nullptr, 0, &without_body);
  const Eigen::Vector3d thigh =
      0.5 * ((*a.frames[5].keypoints_3d)[1] + (*a.frames[5].keypoints_3d)[2]);
  const Eigen::Vector2d px = *camera.Project(thigh) * 2.0;
  EXPECT_EQ(without_body.at<cv::Vec3b>(static_cast<int>(px.y()), static_cast<int>(px.x())),
            cv::Vec3b(100, 100, 100));
  const cv::Rect view(0, 80, 640, 300);
  EXPECT_GT(MeanAbsDiff(with_body(view), without_body(view)), 1.0);
  // No record at all is the same as a lost one.
  OverlayRenderer none(camera, 320, 240, 30.0);
  cv::Mat nothing;
  none.Draw(6, Grey(320, 240), nullptr, nullptr, 0, &nothing);
  EXPECT_EQ(MeanAbsDiff(nothing(view), without_body(view)), 0.0);
}

TEST(OverlayRenderer, IsCausalAndRepeatable) {
  const io::AnalysisFile a = SyntheticAnalysis();
  const Camera camera = CameraOf(a.camera);
  OverlayRenderer one(camera, 320, 240, 30.0), two(camera, 320, 240, 30.0);
  cv::Mat x, y;
  for (int k = 0; k <= 30; ++k) one.Draw(k, Grey(320, 240), &a.frames[k], &a.jumps[0], 1, &x);
  for (int k = 0; k <= 30; ++k) two.Draw(k, Grey(320, 240), &a.frames[k], &a.jumps[0], 1, &y);
  EXPECT_EQ(MeanAbsDiff(x, y), 0.0);
  // Going back in time clears the trail: frame 30 drawn afresh differs (no trail, empty trace).
  cv::Mat fresh;
  one.Draw(30, Grey(320, 240), &a.frames[30], &a.jumps[0], 1, &fresh);
  EXPECT_GT(MeanAbsDiff(fresh, x), 0.0);
}

TEST(OverlayRenderer, WrongFrameSizeIsInputError) {
  const io::AnalysisFile a = SyntheticAnalysis();
  OverlayRenderer renderer(CameraOf(a.camera), 320, 240, 30.0);
  cv::Mat out;
  EXPECT_THROW(renderer.Draw(0, Grey(321, 240), &a.frames[0], nullptr, 0, &out), InputError);
}

TEST(OverlayOptions, CheckNamesTheField) {
  OverlayOptions options;
  options.trace_seconds = 0.0;
  try {
    options.Check();
    FAIL();
  } catch (const InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("trace_seconds"), std::string::npos);
  }
}

TEST(CameraOf, MissingPoseIsInputError) {
  io::CameraFile camera = SyntheticAnalysis().camera;
  camera.pose.reset();
  EXPECT_THROW(CameraOf(camera), InputError);
}

}  // namespace
}  // namespace takeoff::report
