#include "takeoff/motion/body_sample.h"

namespace takeoff {

std::vector<bool> BodySeries::ValidMask() const {
  std::vector<bool> mask(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) mask[i] = samples[i].valid;
  return mask;
}

std::optional<Eigen::Quaterniond> WorldFromBodyFromKeypoints(const BodySample& sample) {
  const Eigen::Vector3d trunk = sample.at(Keypoint::kNeck) - sample.at(Keypoint::kPelvis);
  const Eigen::Vector3d hips = sample.at(Keypoint::kLeftHip) - sample.at(Keypoint::kRightHip);
  constexpr double kMinLengthM = 1e-3;
  if (!trunk.allFinite() || !hips.allFinite() || trunk.norm() < kMinLengthM) return std::nullopt;
  const Eigen::Vector3d z = trunk.normalized();
  const Eigen::Vector3d lateral = hips - hips.dot(z) * z;
  if (lateral.norm() < kMinLengthM) return std::nullopt;
  const Eigen::Vector3d y = lateral.normalized();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d world_from_body;
  world_from_body << x, y, z;
  return Eigen::Quaterniond(world_from_body).normalized();
}

std::optional<Eigen::Quaterniond> WorldFromBody(const BodySample& sample) {
  if (sample.world_from_body) return sample.world_from_body->normalized();
  return WorldFromBodyFromKeypoints(sample);
}

}  // namespace takeoff
