#include "takeoff/body/projection.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "takeoff/body/anthropometry.h"
#include "takeoff/body/clone_body.h"

namespace takeoff {
namespace {

Camera MakeCamera(bool distorted) {
  CameraIntrinsics k;
  if (distorted) k.distortion = {-0.2, 0.05, 0.001, -0.002, 0.0};
  return Camera(k, CameraPose{1.1, DegToRad(-4), DegToRad(1)});
}

TEST(ProjectBodyPoint, ChainsBodyCameraImage) {
  const Skeleton skeleton(DefaultDimensions(Athlete::Default(Sex::kMale)));
  const Camera camera = MakeCamera(true);
  std::mt19937 rng(51);
  for (int trial = 0; trial < 100; ++trial) {
    const SegmentPoses poses = ForwardKinematics(skeleton, SampleRandomPose(&rng, Eigen::Vector3d(0, 5, 1)));
    const Eigen::Vector3d b(0.01, 0.02, -0.05);
    const auto pixel = ProjectBodyPoint(camera, poses, Segment::kLeftShank, b);
    ASSERT_TRUE(pixel.has_value());
    ASSERT_LT((*pixel - *camera.Project(PointInWorld(poses, Segment::kLeftShank, b))).norm(), 1e-12);
  }
}

TEST(ProjectBodyPoint, AnalyticPoseJacobianMatchesNumeric) {
  const Skeleton skeleton(DefaultDimensions(Athlete::Default(Sex::kFemale)));
  std::mt19937 rng(52);
  std::uniform_int_distribution<int> pick(0, kNumSegments - 1);
  std::normal_distribution<double> offset(0.0, 0.08);
  for (bool distorted : {false, true}) {
    const Camera camera = MakeCamera(distorted);
    for (int trial = 0; trial < 300; ++trial) {
      const Pose pose = SampleRandomPose(&rng, Eigen::Vector3d(0.2, 4.5, 1.0));
      const Segment segment = static_cast<Segment>(pick(rng));
      const Eigen::Vector3d b(offset(rng), offset(rng), offset(rng));
      Eigen::Vector2d pixel;
      PixelPoseJacobian analytic;
      ASSERT_TRUE(ProjectBodyPointWithJacobian(camera, pose, ForwardKinematics(skeleton, pose),
                                               segment, b, &pixel, &analytic));
      const PoseVector x = pose.ToVector();
      const double scale = analytic.norm();
      for (int k = 0; k < kNumPoseDofs; ++k) {
        const double h = 1e-6;
        PoseVector plus = x, minus = x;
        plus[k] += h;
        minus[k] -= h;
        const Eigen::Vector2d numeric =
            (*ProjectBodyPoint(camera, ForwardKinematics(skeleton, Pose::FromVector(plus)), segment, b) -
             *ProjectBodyPoint(camera, ForwardKinematics(skeleton, Pose::FromVector(minus)), segment, b)) /
            (2 * h);
        ASSERT_LE((analytic.col(k) - numeric).norm(), 1e-6 * std::max(numeric.norm(), 1e-3 * scale))
            << "column " << k << " distorted " << distorted;
      }
    }
  }
}

TEST(ProjectSegmentPoints, MatchesOnePointAtATime) {
  const Skeleton skeleton(DefaultDimensions(Athlete::Default(Sex::kMale)));
  const CloneBody body(skeleton);
  const Camera camera = MakeCamera(true);
  std::mt19937 rng(53);
  const SegmentPoses poses = ForwardKinematics(skeleton, SampleRandomPose(&rng, Eigen::Vector3d(0, 4, 1)));
  std::vector<Eigen::Vector3d> points(CloneBody::kPointsPerSegment);
  std::vector<Eigen::Vector2d> pixels(points.size());
  std::vector<uint8_t> visible(points.size());
  for (int s = 0; s < kNumSegments; ++s) {
    const Segment segment = static_cast<Segment>(s);
    for (int i = 0; i < CloneBody::kPointsPerSegment; ++i) points[i] = body.point(segment, i).point_in_segment;
    ProjectSegmentPoints(camera, poses[s], points, pixels, visible);
    for (int i = 0; i < CloneBody::kPointsPerSegment; ++i) {
      const auto expected = ProjectBodyPoint(camera, poses, segment, points[i]);
      ASSERT_EQ(visible[i] == 1, expected.has_value());
      if (expected) {
        ASSERT_LT((pixels[i] - *expected).norm(), 1e-9);
      }
    }
  }
  // Behind the camera: nothing visible.
  Pose behind = StandingPose(skeleton, 0.0, -3.0);
  const SegmentPoses poses_behind = ForwardKinematics(skeleton, behind);
  ProjectSegmentPoints(camera, poses_behind[0], points, pixels, visible);
  for (uint8_t v : visible) ASSERT_EQ(v, 0);
}

}  // namespace
}  // namespace takeoff
