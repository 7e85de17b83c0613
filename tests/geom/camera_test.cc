#include "takeoff/geom/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "takeoff/core/error.h"

namespace takeoff {
namespace {

CameraIntrinsics Distorted() {
  CameraIntrinsics k;
  k.distortion = {-0.25, 0.08, 0.001, -0.0015, -0.01};
  return k;
}

TEST(CameraPose, LevelCameraLooksAlongWorldY) {
  const Rigid3d world_from_camera = WorldFromCamera(CameraPose{1.2, 0.0, 0.0});
  const Eigen::Matrix3d r = world_from_camera.rotation.toRotationMatrix();
  EXPECT_LT((r.col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-12);   // right
  EXPECT_LT((r.col(1) + Eigen::Vector3d::UnitZ()).norm(), 1e-12);   // down
  EXPECT_LT((r.col(2) - Eigen::Vector3d::UnitY()).norm(), 1e-12);   // forward
  EXPECT_LT((world_from_camera.translation - Eigen::Vector3d(0, 0, 1.2)).norm(), 1e-12);
}

TEST(CameraPose, NegativePitchLooksDown) {
  const Rigid3d world_from_camera = WorldFromCamera(CameraPose{1.2, -0.1, 0.0});
  const Eigen::Vector3d axis = world_from_camera.rotation * Eigen::Vector3d::UnitZ();
  EXPECT_LT(axis.z(), 0.0);
  EXPECT_NEAR(axis.x(), 0.0, 1e-12);
  EXPECT_NEAR(std::asin(axis.z()), -0.1, 1e-12);
  // A point on the floor straight ahead projects below the image centre.
  const Camera camera(CameraIntrinsics(), CameraPose{1.2, -0.1, 0.0});
  EXPECT_GT(camera.Project(Eigen::Vector3d(0, 5, 0))->y(), 120.0);
}

TEST(CameraPose, RoundTripsThroughWorldFromCamera) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-0.6, 0.6);
  for (int trial = 0; trial < 100; ++trial) {
    const CameraPose pose{0.5 + trial * 0.01, angle(rng), angle(rng)};
    const CameraPose back = CameraPoseFromWorldFromCamera(WorldFromCamera(pose));
    ASSERT_NEAR(back.height, pose.height, 1e-12);
    ASSERT_NEAR(back.pitch, pose.pitch, 1e-12);
    ASSERT_NEAR(back.roll, pose.roll, 1e-12);
  }
}

TEST(Camera, OpticalAxisProjectsToPrincipalPointInFormatsConvention) {
  const Camera camera{CameraIntrinsics(), Rigid3d()};
  const Eigen::Vector2d pixel = *camera.ProjectFromCamera(Eigen::Vector3d(0, 0, 3));
  EXPECT_DOUBLE_EQ(pixel.x(), 160.0);  // the exact centre of a 320-wide image
  EXPECT_DOUBLE_EQ(pixel.y(), 120.0);
  EXPECT_DOUBLE_EQ(PixelToOpenCv(pixel).x(), 159.5);
  EXPECT_DOUBLE_EQ(PixelFromOpenCv(PixelToOpenCv(pixel)).y(), 120.0);
  EXPECT_DOUBLE_EQ(camera.OpenCvCameraMatrix()(0, 2), 159.5);
}

TEST(Camera, PointBehindCameraDoesNotProject) {
  const Camera camera{CameraIntrinsics(), Rigid3d()};
  EXPECT_FALSE(camera.ProjectFromCamera(Eigen::Vector3d(0, 0, -1)).has_value());
  EXPECT_FALSE(camera.ProjectFromCamera(Eigen::Vector3d(1, 1, 0)).has_value());
  Eigen::Vector2d pixel(7, 7);
  EXPECT_FALSE(camera.ProjectFromCameraWithJacobian(Eigen::Vector3d(0, 0, -2), &pixel, nullptr));
  EXPECT_EQ(pixel, Eigen::Vector2d(7, 7));
}

TEST(Camera, ProjectThenBackProjectReturnsThePoint) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> lateral(-0.4, 0.4);
  std::uniform_real_distribution<double> depth(0.5, 12.0);
  for (const CameraIntrinsics& intrinsics : {CameraIntrinsics(), Distorted()}) {
    const Camera camera(intrinsics, CameraPose{1.1, -0.07, 0.02});
    for (int trial = 0; trial < 1000; ++trial) {
      const double z = depth(rng);
      const Eigen::Vector3d point_in_cam(lateral(rng) * z, lateral(rng) * z, z);
      const Eigen::Vector2d pixel = *camera.ProjectFromCamera(point_in_cam);
      ASSERT_LT((camera.BackProject(pixel, z) - point_in_cam).norm(), 1e-9 * z);
      const Eigen::Vector3d point_in_world = camera.world_from_camera() * point_in_cam;
      const Eigen::Vector2d pixel_w = *camera.Project(point_in_world);
      ASSERT_LT((camera.BackProjectToWorld(pixel_w, z) - point_in_world).norm(), 1e-9 * z);
    }
  }
}

TEST(Camera, AnalyticJacobianMatchesNumeric) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> lateral(-0.4, 0.4);
  std::uniform_real_distribution<double> depth(0.5, 12.0);
  for (const CameraIntrinsics& intrinsics : {CameraIntrinsics(), Distorted()}) {
    const Camera camera(intrinsics, Rigid3d());
    for (int trial = 0; trial < 500; ++trial) {
      const double z = depth(rng);
      const Eigen::Vector3d p(lateral(rng) * z, lateral(rng) * z, z);
      Eigen::Vector2d pixel;
      Eigen::Matrix<double, 2, 3> analytic;
      ASSERT_TRUE(camera.ProjectFromCameraWithJacobian(p, &pixel, &analytic));
      ASSERT_LT((pixel - *camera.ProjectFromCamera(p)).norm(), 1e-12);
      for (int k = 0; k < 3; ++k) {
        const double h = 1e-6 * z;
        Eigen::Vector3d dp = Eigen::Vector3d::Zero();
        dp[k] = h;
        const Eigen::Vector2d numeric =
            (*camera.ProjectFromCamera(p + dp) - *camera.ProjectFromCamera(p - dp)) / (2 * h);
        ASSERT_LT((analytic.col(k) - numeric).norm(), 1e-6 * analytic.col(k).norm() + 1e-6)
            << "column " << k;
      }
    }
  }
}

TEST(CameraIntrinsics, CheckNamesTheField) {
  CameraIntrinsics k;
  k.fx = -3;
  try {
    k.Check();
    FAIL();
  } catch (const InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("fx = -3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace takeoff
