#include "takeoff/body/mass_model.h"

#include <Eigen/Eigenvalues>

#include "takeoff/geom/rotation.h"

namespace takeoff {

MassModel::MassModel(const Athlete& athlete, const Skeleton& skeleton) {
  athlete.Check();
  const std::array<SegmentInertiaFractions, kNumSegments> fractions =
      SegmentInertiaTable(athlete.sex);
  total_mass_ = 0;
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentGeometry& g = skeleton.geometry(static_cast<Segment>(s));
    const SegmentInertiaFractions& f = fractions[s];
    const double length = (g.spine_end - g.spine_start).norm();
    SegmentMass& out = segments_[s];
    out.mass = f.mass_fraction * athlete.mass;
    out.com_in_segment = g.spine_start + f.com_fraction * (g.spine_end - g.spine_start);
    const Eigen::Vector3d rg = f.rg * length;
    out.inertia_about_com = (out.mass * rg.cwiseProduct(rg)).asDiagonal();
    total_mass_ += out.mass;
  }
}

Eigen::Vector3d MassModel::CenterOfMass(const SegmentPoses& world_from_segment) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int s = 0; s < kNumSegments; ++s) {
    sum += segments_[s].mass * (world_from_segment[s] * segments_[s].com_in_segment);
  }
  return sum / total_mass_;
}

Eigen::Matrix3d MassModel::InertiaAboutCom(const SegmentPoses& world_from_segment) const {
  const Eigen::Vector3d com = CenterOfMass(world_from_segment);
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentMass& seg = segments_[s];
    if (seg.mass <= 0) continue;
    const Eigen::Matrix3d r = world_from_segment[s].rotation.toRotationMatrix();
    const Eigen::Vector3d d = world_from_segment[s] * seg.com_in_segment - com;
    inertia += r * seg.inertia_about_com * r.transpose();
    inertia += seg.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return 0.5 * (inertia + inertia.transpose());
}

PrincipalAxes PrincipalAxesOf(const Eigen::Matrix3d& inertia) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(inertia);
  PrincipalAxes axes;
  axes.moments = solver.eigenvalues();
  axes.axes = solver.eigenvectors();
  if (axes.axes.determinant() < 0) axes.axes.col(2) = -axes.axes.col(2);
  axes.longitudinal = axes.axes.col(0);
  return axes;
}

PrincipalAxes MassModel::ComputePrincipalAxes(const SegmentPoses& world_from_segment) const {
  PrincipalAxes axes = PrincipalAxesOf(InertiaAboutCom(world_from_segment));
  const Eigen::Vector3d neck =
      0.5 * (world_from_segment[static_cast<int>(Segment::kLeftUpperArm)].translation +
             world_from_segment[static_cast<int>(Segment::kRightUpperArm)].translation);
  const Eigen::Vector3d pelvis = world_from_segment[0].translation;
  if (axes.longitudinal.dot(neck - pelvis) < 0) {
    axes.longitudinal = -axes.longitudinal;
    axes.axes.col(0) = -axes.axes.col(0);
    axes.axes.col(1) = -axes.axes.col(1);  // keep right-handed
  }
  return axes;
}

Eigen::Vector3d MassModel::AngularMomentum(
    const SegmentPoses& world_from_segment,
    const std::array<Eigen::Vector3d, kNumSegments>& com_velocity,
    const std::array<Eigen::Vector3d, kNumSegments>& angular_velocity) const {
  const Eigen::Vector3d com = CenterOfMass(world_from_segment);
  Eigen::Vector3d com_velocity_body = Eigen::Vector3d::Zero();
  for (int s = 0; s < kNumSegments; ++s) com_velocity_body += segments_[s].mass * com_velocity[s];
  com_velocity_body /= total_mass_;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentMass& seg = segments_[s];
    if (seg.mass <= 0) continue;
    const Eigen::Matrix3d r = world_from_segment[s].rotation.toRotationMatrix();
    const Eigen::Vector3d d = world_from_segment[s] * seg.com_in_segment - com;
    h += seg.mass * d.cross(com_velocity[s] - com_velocity_body);
    h += r * (seg.inertia_about_com * (r.transpose() * angular_velocity[s]));
  }
  return h;
}

Eigen::Vector3d MassModel::AngularMomentum(const SegmentPoses& world_from_segment_t0,
                                           const SegmentPoses& world_from_segment_t1,
                                           double dt) const {
  SegmentPoses mid;
  std::array<Eigen::Vector3d, kNumSegments> velocity;
  std::array<Eigen::Vector3d, kNumSegments> omega;
  for (int s = 0; s < kNumSegments; ++s) {
    const Rigid3d& a = world_from_segment_t0[s];
    const Rigid3d& b = world_from_segment_t1[s];
    mid[s].rotation = a.rotation.slerp(0.5, b.rotation);
    mid[s].translation = 0.5 * (a.translation + b.translation);
    // Keep the COM at the midpoint of its two positions.
    const Eigen::Vector3d com0 = a * segments_[s].com_in_segment;
    const Eigen::Vector3d com1 = b * segments_[s].com_in_segment;
    mid[s].translation += 0.5 * (com0 + com1) - mid[s] * segments_[s].com_in_segment;
    velocity[s] = (com1 - com0) / dt;
    omega[s] = RotationVectorFromQuaternion(b.rotation * a.rotation.conjugate()) / dt;
  }
  return AngularMomentum(mid, velocity, omega);
}

}  // namespace takeoff
