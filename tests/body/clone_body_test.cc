#include "takeoff/body/clone_body.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace takeoff {
namespace {

Skeleton DefaultSkeleton() { return Skeleton(DefaultDimensions(Athlete::Default(Sex::kFemale))); }

TEST(CloneBody, GridIsContiguousAndFixed) {
  const CloneBody body(DefaultSkeleton());
  EXPECT_EQ(CloneBody::kNumPoints, 18 * CloneBody::kPointsPerSegment);
  for (int s = 0; s < kNumSegments; ++s) {
    const Segment segment = static_cast<Segment>(s);
    const SurfacePoint* points = body.segment_points(segment);
    for (int ring = 0; ring < CloneBody::kNumRings; ++ring) {
      for (int sector = 0; sector < CloneBody::kNumSectors; ++sector) {
        const int index = CloneBody::GridIndex(ring, sector);
        const SurfacePoint& p = points[index];
        ASSERT_EQ(&p, &body.point(segment, index));
        ASSERT_NEAR(p.d, (ring + 0.5) / CloneBody::kNumRings, 1e-15);
        ASSERT_NEAR(p.theta, 2 * M_PI * sector / CloneBody::kNumSectors, 1e-15);
        ASSERT_GT(p.r, 0.0);
        ASSERT_GT(p.a_r, 0.0);
        ASSERT_GT(p.e_r, 0.0);
        ASSERT_LT((p.point_in_segment - body.PointInSegment(segment, p.d, p.theta, p.r)).norm(), 1e-15);
      }
    }
  }
}

TEST(CloneBody, CrossSectionIsNotACylinder) {
  const CloneBody body(DefaultSkeleton());
  const Segment trunk = Segment::kUpperTrunk;
  const double r_side = body.point(trunk, CloneBody::GridIndex(4, 0)).r;                         // along width
  const double r_front = body.point(trunk, CloneBody::GridIndex(4, CloneBody::kNumSectors / 4)).r;  // along depth
  EXPECT_GT(r_side, 1.2 * r_front);
  EXPECT_NEAR(SuperellipseRadius(0.2, 0.1, 2.0, 0.0), 0.2, 1e-15);
  EXPECT_NEAR(SuperellipseRadius(0.2, 0.1, 2.0, M_PI / 2), 0.1, 1e-12);
  EXPECT_NEAR(SuperellipseRadius(0.1, 0.1, 2.0, 0.7), 0.1, 1e-15);  // circle
}

TEST(CloneBody, ObserveRadiusBlendsByAccuracyWithinElasticity) {
  CloneBody body(DefaultSkeleton());
  const Segment thigh = Segment::kLeftThigh;
  const int index = CloneBody::GridIndex(3, 5);
  const SurfacePoint before = body.point(thigh, index);
  // A small change: exact weighted mean.
  const double observed = before.r + 0.5 * before.e_r;
  body.ObserveRadius(thigh, index, observed, before.a_r);
  EXPECT_NEAR(body.point(thigh, index).r, 0.5 * (before.r + observed), 1e-15);
  EXPECT_NEAR(body.point(thigh, index).a_r, 2 * before.a_r, 1e-9);
  // A huge change: bounded by the elasticity.
  const double r = body.point(thigh, index).r;
  body.ObserveRadius(thigh, index, r + 10.0, 1e9);
  EXPECT_NEAR(body.point(thigh, index).r, r + before.e_r, 1e-15);
  // The cached point follows the radius.
  const SurfacePoint& p = body.point(thigh, index);
  EXPECT_LT((p.point_in_segment - body.PointInSegment(thigh, p.d, p.theta, p.r)).norm(), 1e-15);
}

TEST(CloneBody, ObserveColourAveragesHueOnTheCircle) {
  CloneBody body(DefaultSkeleton());
  const Segment head = Segment::kHead;
  body.SetAccuracy(head, 0, body.point(head, 0).a_r, 1.0);
  body.ObserveColour(head, 0, Eigen::Vector3d(0.95, 0.4, 0.6), 1e6);
  EXPECT_NEAR(body.point(head, 0).hsi[0], 0.95, 1e-5);
  body.ObserveColour(head, 0, Eigen::Vector3d(0.05, 0.4, 0.6), body.point(head, 0).a_hsi);
  const double hue = body.point(head, 0).hsi[0];
  EXPECT_LT(std::min(hue, 1.0 - hue), 1e-5);  // 0 (or 1), not 0.5
  EXPECT_GT(body.point(head, 0).a_hsi, 1e6);
}

TEST(CloneBody, SurfacePointsMoveRigidlyWithTheirSegment) {
  const Skeleton skeleton = DefaultSkeleton();
  const CloneBody body(skeleton);
  std::mt19937 rng(41);
  for (int trial = 0; trial < 100; ++trial) {
    const SegmentPoses poses = ForwardKinematics(skeleton, SampleRandomPose(&rng, Eigen::Vector3d(0, 4, 1)));
    for (int s = 0; s < kNumSegments; ++s) {
      const Segment segment = static_cast<Segment>(s);
      const SegmentGeometry& g = skeleton.geometry(segment);
      const Eigen::Vector3d a = PointInWorld(poses, segment, g.spine_start);
      const Eigen::Vector3d axis = (PointInWorld(poses, segment, g.spine_end) - a).normalized();
      for (int i = 0; i < CloneBody::kPointsPerSegment; i += 7) {
        const SurfacePoint& p = body.point(segment, i);
        const Eigen::Vector3d w = body.PointInWorld(poses, segment, i) - a;
        // Distance from the spine line is the radius.
        ASSERT_NEAR((w - w.dot(axis) * axis).norm(), p.r, 1e-12);
      }
    }
  }
}

}  // namespace
}  // namespace takeoff
