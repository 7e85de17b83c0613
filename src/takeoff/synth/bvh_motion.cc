#include "takeoff/synth/bvh_motion.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "takeoff/core/error.h"
#include "takeoff/geom/rotation.h"

namespace takeoff::synth {
namespace {

// CMU joint names for our keypoints ("" = computed from others).
struct JointNames {
  const char* hips = "Hips";
  const char* l_hip = "LeftUpLeg";
  const char* l_knee = "LeftLeg";
  const char* l_ankle = "LeftFoot";
  const char* l_toe = "LeftToeBase_end";
  const char* r_hip = "RightUpLeg";
  const char* r_knee = "RightLeg";
  const char* r_ankle = "RightFoot";
  const char* r_toe = "RightToeBase_end";
  const char* head = "Head";
  const char* head_top = "Head_end";
  const char* l_shoulder = "LeftArm";
  const char* l_elbow = "LeftForeArm";
  const char* l_wrist = "LeftHand";
  const char* r_shoulder = "RightArm";
  const char* r_elbow = "RightForeArm";
  const char* r_wrist = "RightHand";
};

int Require(const io::BvhMotion& motion, const char* name) {
  const int index = motion.FindJoint(name);
  if (index < 0) {
    throw InputError(std::string("BVH has no joint '") + name +
                     "' (the retargeting expects the CMU skeleton's joint names)");
  }
  return index;
}

Eigen::Vector3d OursFromBvh(const Eigen::Vector3d& p) { return {p.x(), -p.z(), p.y()}; }

double WeightOf(int keypoint) {
  // Toes and the head fix orientation; the rest fix position.
  return keypoint == static_cast<int>(Keypoint::kHead) ? 0.7 : 1.0;
}

}  // namespace

void BvhRetargetOptions::Check() const {
  CheckOption(from_frame >= 0, "from_frame", from_frame, "from_frame >= 0");
  CheckOption(to_frame < 0 || to_frame > from_frame, "to_frame", to_frame,
              "to_frame > from_frame (or -1)");
  CheckOption(iterations >= 1 && iterations <= 100, "iterations", iterations,
              "1 <= iterations <= 100");
}

Keypoints BvhKeypoints(const io::BvhMotion& motion, int frame) {
  const JointNames n;
  std::vector<Eigen::Isometry3d> world;
  io::BvhWorldTransforms(motion, frame, &world);
  auto at = [&](const char* name) { return OursFromBvh(world[Require(motion, name)].translation()); };
  Keypoints k;
  k[static_cast<int>(Keypoint::kLeftHip)] = at(n.l_hip);
  k[static_cast<int>(Keypoint::kLeftKnee)] = at(n.l_knee);
  k[static_cast<int>(Keypoint::kLeftAnkle)] = at(n.l_ankle);
  k[static_cast<int>(Keypoint::kLeftToe)] = at(n.l_toe);
  k[static_cast<int>(Keypoint::kRightHip)] = at(n.r_hip);
  k[static_cast<int>(Keypoint::kRightKnee)] = at(n.r_knee);
  k[static_cast<int>(Keypoint::kRightAnkle)] = at(n.r_ankle);
  k[static_cast<int>(Keypoint::kRightToe)] = at(n.r_toe);
  k[static_cast<int>(Keypoint::kLeftShoulder)] = at(n.l_shoulder);
  k[static_cast<int>(Keypoint::kLeftElbow)] = at(n.l_elbow);
  k[static_cast<int>(Keypoint::kLeftWrist)] = at(n.l_wrist);
  k[static_cast<int>(Keypoint::kRightShoulder)] = at(n.r_shoulder);
  k[static_cast<int>(Keypoint::kRightElbow)] = at(n.r_elbow);
  k[static_cast<int>(Keypoint::kRightWrist)] = at(n.r_wrist);
  k[static_cast<int>(Keypoint::kPelvis)] =
      0.5 * (k[static_cast<int>(Keypoint::kLeftHip)] + k[static_cast<int>(Keypoint::kRightHip)]);
  k[static_cast<int>(Keypoint::kNeck)] = 0.5 * (k[static_cast<int>(Keypoint::kLeftShoulder)] +
                                                k[static_cast<int>(Keypoint::kRightShoulder)]);
  k[static_cast<int>(Keypoint::kHead)] = 0.5 * (at(n.head) + at(n.head_top));
  return k;
}

double EstimateStature(const io::BvhMotion& motion) {
  const JointNames n;
  std::vector<Eigen::Isometry3d> rest;
  io::BvhWorldTransforms(motion, -1, &rest);  // all channels zero
  auto p = [&](const char* name) { return rest[Require(motion, name)].translation(); };
  // Leg length (hip to ankle joint centre along the bones): CMU's rest pose
  // splays the legs and its head end site is not the vertex, so heights are
  // not measured directly. Hip joint height is 0.53 of stature and the ankle
  // joint 0.039 of it (de Leva's reference subjects, docs/body_model.md).
  const double leg = 0.5 * ((p(n.l_hip) - p(n.l_knee)).norm() + (p(n.l_knee) - p(n.l_ankle)).norm() +
                            (p(n.r_hip) - p(n.r_knee)).norm() + (p(n.r_knee) - p(n.r_ankle)).norm());
  return leg / (0.53 - 0.039);
}

BodyDimensions BvhDimensions(const io::BvhMotion& motion, const BodyDimensions& defaults) {
  const JointNames n;
  std::vector<Eigen::Isometry3d> rest;
  io::BvhWorldTransforms(motion, -1, &rest);
  auto p = [&](const char* name) { return rest[Require(motion, name)].translation(); };
  auto mean_length = [&](const char* a, const char* b, const char* c, const char* d) {
    return 0.5 * ((p(a) - p(b)).norm() + (p(c) - p(d)).norm());
  };
  BodyDimensions d = defaults;
  auto set = [&](Dimension which, double value) {
    // Only plausible measurements replace the defaults.
    const double old = d[static_cast<int>(which)];
    if (value > 0.5 * old && value < 1.6 * old) d[static_cast<int>(which)] = value;
  };
  set(Dimension::kThighLength, mean_length(n.l_hip, n.l_knee, n.r_hip, n.r_knee));
  set(Dimension::kShankLength, mean_length(n.l_knee, n.l_ankle, n.r_knee, n.r_ankle));
  set(Dimension::kUpperArmLength, mean_length(n.l_shoulder, n.l_elbow, n.r_shoulder, n.r_elbow));
  set(Dimension::kForearmLength, mean_length(n.l_elbow, n.l_wrist, n.r_elbow, n.r_wrist));
  set(Dimension::kHipWidth, (p(n.l_hip) - p(n.r_hip)).norm());
  set(Dimension::kShoulderWidth, (p(n.l_shoulder) - p(n.r_shoulder)).norm());
  return d;
}

Pose RetargetedMotion::PoseAt(double t) const {
  const double x = std::clamp(t / frame_time_s, 0.0, static_cast<double>(poses.size() - 1));
  const size_t i = std::min(static_cast<size_t>(x), poses.size() - 1);
  const size_t j = std::min(i + 1, poses.size() - 1);
  const double w = x - static_cast<double>(i);
  Pose pose;
  pose.root_position = (1 - w) * poses[i].root_position + w * poses[j].root_position;
  pose.joint_angles = (1 - w) * poses[i].joint_angles + w * poses[j].joint_angles;
  const Eigen::Quaterniond a = QuaternionFromRotationVector(poses[i].root_rotation);
  const Eigen::Quaterniond b = QuaternionFromRotationVector(poses[j].root_rotation);
  pose.root_rotation = RotationVectorFromQuaternion(a.slerp(w, b));
  return pose;
}

RetargetedMotion RetargetBvh(const io::BvhMotion& motion, const Skeleton& skeleton,
                             const BvhRetargetOptions& options) {
  options.Check();
  const int last = options.to_frame < 0 ? motion.num_frames - 1
                                        : std::min(options.to_frame, motion.num_frames - 1);
  if (options.from_frame > last) {
    throw UsageError("--from " + std::to_string(options.from_frame) + " is past the last frame " +
                     std::to_string(last) + " of the BVH file");
  }
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(options.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  RetargetedMotion result;
  result.frame_time_s = motion.frame_time_s;
  result.poses.reserve(last - options.from_frame + 1);

  constexpr int kResiduals = 3 * kNumKeypoints + kNumJointDofs;
  using Residual = Eigen::Matrix<double, kResiduals, 1>;
  using Jacobian = Eigen::Matrix<double, kResiduals, kNumPoseDofs>;
  constexpr double kPriorWeight = 0.02;  // metres of keypoint error per spread of a DOF

  auto residual = [&](const PoseVector& x, const Keypoints& target, Residual* r) {
    const Pose pose = Pose::FromVector(x);
    const Keypoints k = KeypointsFromPose(skeleton, pose);
    for (int i = 0; i < kNumKeypoints; ++i) {
      r->segment<3>(3 * i) = WeightOf(i) * (k[i] - target[i]);
    }
    for (int d = 0; d < kNumJointDofs; ++d) {
      const DofInfo& info = kDofTable[d];
      (*r)[3 * kNumKeypoints + d] = kPriorWeight * (x[kNumRootDofs + d] - info.equilibrium) / info.spread;
    }
  };

  Pose current;
  bool first = true;
  double error_sum = 0;
  int error_count = 0;
  Residual r, r_trial;
  Jacobian jacobian;
  for (int frame = options.from_frame; frame <= last; ++frame) {
    Keypoints target = BvhKeypoints(motion, frame);
    for (auto& p : target) p = yaw * p;
    if (first) {
      // Initialise the root from the hips and the trunk.
      const Eigen::Vector3d pelvis = target[static_cast<int>(Keypoint::kPelvis)];
      const Eigen::Vector3d right = (target[static_cast<int>(Keypoint::kRightHip)] -
                                     target[static_cast<int>(Keypoint::kLeftHip)]).normalized();
      Eigen::Vector3d up = target[static_cast<int>(Keypoint::kNeck)] - pelvis;
      up = (up - up.dot(right) * right).normalized();
      Eigen::Matrix3d world_from_pelvis;
      world_from_pelvis << right, up.cross(right), up;
      current.root_position = pelvis;
      current.root_rotation = RotationVectorFromQuaternion(Eigen::Quaterniond(world_from_pelvis));
      current.joint_angles.setZero();
      first = false;
    }
    PoseVector x = current.ToVector();
    double lambda = 1e-3;
    residual(x, target, &r);
    double cost = r.squaredNorm();
    for (int it = 0; it < options.iterations; ++it) {
      constexpr double kStep = 1e-6;
      for (int c = 0; c < kNumPoseDofs; ++c) {
        PoseVector xp = x;
        xp[c] += kStep;
        residual(xp, target, &r_trial);
        jacobian.col(c) = (r_trial - r) / kStep;
      }
      const Eigen::Matrix<double, kNumPoseDofs, kNumPoseDofs> jtj = jacobian.transpose() * jacobian;
      const PoseVector jtr = jacobian.transpose() * r;
      bool improved = false;
      for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
        Eigen::Matrix<double, kNumPoseDofs, kNumPoseDofs> a = jtj;
        a.diagonal() += lambda * (jtj.diagonal().array() + 1e-9).matrix();
        const PoseVector step = a.ldlt().solve(-jtr);
        Pose trial = Pose::FromVector(x + step);
        ClampToLimits(&trial);
        const PoseVector xt = trial.ToVector();
        residual(xt, target, &r_trial);
        const double trial_cost = r_trial.squaredNorm();
        if (trial_cost < cost) {
          x = xt;
          r = r_trial;
          cost = trial_cost;
          lambda = std::max(lambda * 0.3, 1e-7);
          improved = true;
        } else {
          lambda *= 10;
        }
      }
      if (!improved) break;
    }
    current = Pose::FromVector(x);
    const Keypoints fitted = KeypointsFromPose(skeleton, current);
    for (int i = 0; i < kNumKeypoints; ++i) {
      const double e = (fitted[i] - target[i]).norm();
      error_sum += e;
      ++error_count;
      result.max_keypoint_error_m = std::max(result.max_keypoint_error_m, e);
    }
    result.poses.push_back(current);
  }
  result.mean_keypoint_error_m = error_sum / std::max(1, error_count);
  return result;
}

}  // namespace takeoff::synth
