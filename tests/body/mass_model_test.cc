#include "takeoff/body/mass_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "takeoff/geom/rotation.h"

namespace takeoff {
namespace {

Athlete MakeAthlete(Sex sex, double stature, double mass) {
  Athlete athlete;
  athlete.sex = sex;
  athlete.stature = stature;
  athlete.mass = mass;
  return athlete;
}

// The same pose moved rigidly by world_from_world2.
Pose MoveRigidly(const Pose& pose, const Rigid3d& motion) {
  Pose moved = pose;
  moved.root_position = motion * pose.root_position;
  moved.root_rotation = RotationVectorFromQuaternion(
      motion.rotation * QuaternionFromRotationVector(pose.root_rotation));
  return moved;
}

TEST(MassModel, MassesSumToTheAthletesMass) {
  for (Sex sex : {Sex::kFemale, Sex::kMale}) {
    for (double mass : {35.0, 60.0, 92.5}) {
      const Athlete athlete = MakeAthlete(sex, 1.7, mass);
      const MassModel model(athlete, Skeleton(DefaultDimensions(athlete)));
      double sum = 0;
      for (int s = 0; s < kNumSegments; ++s) sum += model.segment(static_cast<Segment>(s)).mass;
      EXPECT_NEAR(sum, mass, 1e-12);
      EXPECT_NEAR(model.total_mass(), mass, 1e-12);
    }
  }
}

TEST(MassModel, StandingComHeightIsAboutFiftySixPercentOfStature) {
  for (Sex sex : {Sex::kFemale, Sex::kMale}) {
    for (double stature : {1.45, 1.60, 1.75, 1.90}) {
      const Athlete athlete = MakeAthlete(sex, stature, 65);
      const Skeleton skeleton(DefaultDimensions(athlete));
      const MassModel model(athlete, skeleton);
      const Eigen::Vector3d com = model.CenterOfMass(ForwardKinematics(skeleton, StandingPose(skeleton)));
      const double fraction = com.z() / stature;
      EXPECT_GT(fraction, 0.54) << static_cast<int>(sex) << " " << stature;
      EXPECT_LT(fraction, 0.58) << static_cast<int>(sex) << " " << stature;
      EXPECT_NEAR(com.x(), 0.0, 1e-12);  // left-right symmetric
    }
  }
}

TEST(MassModel, ComAndInertiaMoveRigidlyWithThePose) {
  const Athlete athlete = MakeAthlete(Sex::kFemale, 1.63, 55);
  const Skeleton skeleton(DefaultDimensions(athlete));
  const MassModel model(athlete, skeleton);
  std::mt19937 rng(31);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Pose pose = SampleRandomPose(&rng, Eigen::Vector3d(n(rng), 4 + n(rng), 1 + n(rng)));
    const Rigid3d motion(QuaternionFromRotationVector(Eigen::Vector3d(n(rng), n(rng), n(rng))),
                         Eigen::Vector3d(n(rng), n(rng), n(rng)));
    const SegmentPoses a = ForwardKinematics(skeleton, pose);
    const SegmentPoses b = ForwardKinematics(skeleton, MoveRigidly(pose, motion));
    ASSERT_LT((model.CenterOfMass(b) - motion * model.CenterOfMass(a)).norm(), 1e-10);
    const Eigen::Matrix3d r = motion.rotation.toRotationMatrix();
    const Eigen::Matrix3d ia = model.InertiaAboutCom(a);
    const Eigen::Matrix3d ib = model.InertiaAboutCom(b);
    ASSERT_LT((ib - r * ia * r.transpose()).norm(), 1e-10 * ia.norm());
    ASSERT_LT((ia - ia.transpose()).norm(), 1e-14 * ia.norm());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(ia);
    ASSERT_GT(solver.eigenvalues().minCoeff(), 0.0);
    // Triangle inequality of principal moments of a real body.
    const Eigen::Vector3d m = solver.eigenvalues();
    ASSERT_LE(m[2], m[0] + m[1] + 1e-12);
  }
}

TEST(MassModel, StandingPrincipalAxisIsVertical) {
  for (Sex sex : {Sex::kFemale, Sex::kMale}) {
    const Athlete athlete = Athlete::Default(sex);
    const Skeleton skeleton(DefaultDimensions(athlete));
    const MassModel model(athlete, skeleton);
    const PrincipalAxes axes =
        model.ComputePrincipalAxes(ForwardKinematics(skeleton, StandingPose(skeleton)));
    const double angle_deg = RadToDeg(std::acos(std::clamp(axes.longitudinal.z(), -1.0, 1.0)));
    EXPECT_LT(angle_deg, 2.0);
    EXPECT_GT(axes.axes.determinant(), 0.0);
    EXPECT_LE(axes.moments[0], axes.moments[1]);
    EXPECT_LE(axes.moments[1], axes.moments[2]);
  }
}

TEST(MassModel, AngularMomentumOfRigidSpinIsInertiaTimesOmega) {
  const Athlete athlete = Athlete::Default(Sex::kMale);
  const Skeleton skeleton(DefaultDimensions(athlete));
  const MassModel model(athlete, skeleton);
  std::mt19937 rng(32);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose pose = SampleRandomPose(&rng, Eigen::Vector3d(0, 4, 1.2));
    const SegmentPoses a = ForwardKinematics(skeleton, pose);
    const Eigen::Vector3d com = model.CenterOfMass(a);
    // Spin the whole body about its COM at omega for dt, and translate it.
    const Eigen::Vector3d omega(2.0, -1.0, 5.0);
    const double dt = 1e-4;
    const Eigen::Quaterniond spin = QuaternionFromRotationVector(omega * dt);
    const Rigid3d motion(spin, com - (spin * com) + Eigen::Vector3d(0, 3.0, 3.0) * dt);
    const SegmentPoses b = ForwardKinematics(skeleton, MoveRigidly(pose, motion));
    const Eigen::Vector3d h = model.AngularMomentum(a, b, dt);
    SegmentPoses mid = a;
    const Eigen::Quaterniond half = QuaternionFromRotationVector(0.5 * omega * dt);
    const Rigid3d half_motion(half, com - (half * com));
    for (int s = 0; s < kNumSegments; ++s) mid[s] = half_motion * a[s];
    const Eigen::Vector3d expected = model.InertiaAboutCom(mid) * omega;
    ASSERT_LT((h - expected).norm(), 1e-5 * expected.norm());
    // A still body has none.
    ASSERT_LT(model.AngularMomentum(a, a, 0.01).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace takeoff
