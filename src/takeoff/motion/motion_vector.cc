#include "takeoff/motion/motion_vector.h"

#include <cmath>
#include <numbers>
#include <string>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"

namespace takeoff {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The angle equal to `angle` modulo 2π that is nearest to `reference`.
double UnwrapNear(double angle, double reference) {
  return angle + kTwoPi * std::round((reference - angle) / kTwoPi);
}

// The rotation vector of `q` (equivalent modulo 2π about its axis) nearest to
// `reference`.
Eigen::Vector3d RotationVectorNear(const Eigen::Quaterniond& q,
                                   const std::optional<Eigen::Vector3d>& reference) {
  const Eigen::AngleAxisd angle_axis(q);
  const Eigen::Vector3d axis = angle_axis.axis();
  const double angle = angle_axis.angle();
  if (!reference) return angle * axis;
  if (angle < 1e-9) {
    // Identity: any multiple of 2π about the reference's own axis.
    const double turns = reference->norm();
    if (turns < 1e-9) return Eigen::Vector3d::Zero();
    const Eigen::Vector3d ref_axis = *reference / turns;
    return ref_axis * (kTwoPi * std::round(turns / kTwoPi));
  }
  // Candidates axis·(angle + 2πk); the best k is near the reference's
  // projection on the axis.
  const double k0 = std::round((reference->dot(axis) - angle) / kTwoPi);
  Eigen::Vector3d best = axis * (angle + kTwoPi * k0);
  for (const double k : {k0 - 1.0, k0 + 1.0}) {
    const Eigen::Vector3d candidate = axis * (angle + kTwoPi * k);
    if ((candidate - *reference).squaredNorm() < (best - *reference).squaredNorm()) {
      best = candidate;
    }
  }
  return best;
}

}  // namespace

MotionVectorLayout::MotionVectorLayout(int num_joint_angles) : num_joint_angles_(num_joint_angles) {
  CheckOption(num_joint_angles >= 0, "num_joint_angles", num_joint_angles, "num_joint_angles >= 0");
}

MotionVectorBuilder::MotionVectorBuilder(const MotionVectorLayout& layout) : layout_(layout) {}

void MotionVectorBuilder::Reset() {
  last_rotation_vector_.reset();
  last_alpha_.reset();
}

bool MotionVectorBuilder::Build(const BodySample& sample,
                                const Eigen::Ref<const Eigen::VectorXd>& joint_angles_rad,
                                Eigen::Ref<Eigen::VectorXd> out) {
  TAKEOFF_CHECK(out.size() == layout_.size());
  TAKEOFF_CHECK(joint_angles_rad.size() == layout_.num_joint_angles());
  if (!sample.valid) return false;
  const std::optional<Eigen::Quaterniond> world_from_body = WorldFromBody(sample);
  if (!world_from_body) return false;
  const Eigen::Vector3d axis = sample.principal_axis.normalized();
  if (!axis.allFinite()) return false;

  out.segment(layout_.JointAngles(), layout_.num_joint_angles()) = joint_angles_rad;
  out.segment<3>(layout_.RootPosition()) = sample.at(Keypoint::kPelvis);
  const Eigen::Vector3d rotation_vector =
      RotationVectorNear(*world_from_body, last_rotation_vector_);
  out.segment<3>(layout_.RootOrientation()) = rotation_vector;
  out.segment<3>(layout_.Com()) = sample.com_in_world;
  double alpha = std::atan2(-axis.y(), axis.z());
  if (last_alpha_) alpha = UnwrapNear(alpha, *last_alpha_);
  const double beta = std::asin(std::clamp(axis.x(), -1.0, 1.0));
  out(layout_.PrincipalAxis()) = alpha;
  out(layout_.PrincipalAxis() + 1) = beta;
  last_rotation_vector_ = rotation_vector;
  last_alpha_ = alpha;
  return true;
}

MotionSeries ComputeMotionSeries(const BodySeries& series,
                                 const SavitzkyGolayFilter::Options& options) {
  options.Check();
  const int num_frames = series.size();
  const int num_angles = static_cast<int>(series.joint_angles_rad.rows());
  if (num_angles > 0) {
    CheckOption(series.joint_angles_rad.cols() == num_frames, "joint_angles_rad.cols()",
                static_cast<double>(series.joint_angles_rad.cols()),
                "joint_angles_rad.cols() == number of frames = " + std::to_string(num_frames));
  }
  MotionSeries result{MotionVectorLayout(num_angles), {}};
  Eigen::MatrixXd raw = Eigen::MatrixXd::Zero(result.layout.size(), num_frames);
  std::vector<bool> valid(num_frames, false);
  MotionVectorBuilder builder(result.layout);
  const Eigen::VectorXd no_angles(0);
  for (int f = 0; f < num_frames; ++f) {
    if (num_angles > 0) {
      valid[f] = builder.Build(series.samples[f], series.joint_angles_rad.col(f), raw.col(f));
    } else {
      valid[f] = builder.Build(series.samples[f], no_angles, raw.col(f));
    }
  }
  result.derivatives = SavitzkyGolayFilter(options).Apply(raw, valid, series.fps);
  return result;
}

LiveMotionVector::LiveMotionVector(const MotionVectorLayout& layout,
                                   const CausalDifferentiator::Options& options, double fps)
    : builder_(layout),
      differentiator_(options, layout.size(), fps),
      scratch_(Eigen::VectorXd::Zero(layout.size())) {}

bool LiveMotionVector::Update(const BodySample& sample,
                              const Eigen::Ref<const Eigen::VectorXd>& joint_angles_rad) {
  const bool ok = builder_.Build(sample, joint_angles_rad, scratch_);
  differentiator_.Update(scratch_, ok);
  return ok;
}

}  // namespace takeoff
