#include "takeoff/pipeline/keypoint_file_source.h"

#include <utility>

namespace takeoff::pipeline {

KeypointFileSource::KeypointFileSource(const std::string& path, float score)
    : frames_(io::ReadAnalysisFile(path).frames), score_(score) {}

const io::FrameRecord* FindFrame(const std::vector<io::FrameRecord>& frames, int64_t index) {
  if (index >= 0 && index < static_cast<int64_t>(frames.size()) && frames[index].frame == index) {
    return &frames[index];
  }
  for (const io::FrameRecord& f : frames) {
    if (f.frame == index) return &f;
  }
  return nullptr;
}

bool KeypointFileSource::Detect(int64_t index, const cv::Mat& /*image*/, const cv::Rect& /*hint*/,
                                track::KeypointEvidence* out) {
  out->Clear();
  out->cell_px = 1;
  const io::FrameRecord* f = FindFrame(frames_, index);
  if (f == nullptr || !f->keypoints_2d) return false;
  using track::CueJoint;
  static constexpr std::pair<CueJoint, Keypoint> kPairs[] = {
      {CueJoint::kLeftShoulder, Keypoint::kLeftShoulder}, {CueJoint::kRightShoulder, Keypoint::kRightShoulder},
      {CueJoint::kLeftElbow, Keypoint::kLeftElbow},       {CueJoint::kRightElbow, Keypoint::kRightElbow},
      {CueJoint::kLeftWrist, Keypoint::kLeftWrist},       {CueJoint::kRightWrist, Keypoint::kRightWrist},
      {CueJoint::kLeftHip, Keypoint::kLeftHip},           {CueJoint::kRightHip, Keypoint::kRightHip},
      {CueJoint::kLeftKnee, Keypoint::kLeftKnee},         {CueJoint::kRightKnee, Keypoint::kRightKnee},
      {CueJoint::kLeftAnkle, Keypoint::kLeftAnkle},       {CueJoint::kRightAnkle, Keypoint::kRightAnkle},
  };
  for (const auto& [joint, keypoint] : kPairs) {
    const auto& p = (*f->keypoints_2d)[static_cast<int>(keypoint)];
    out->Add(joint, Eigen::Vector2f(static_cast<float>(p.x()), static_cast<float>(p.y())), score_);
  }
  return true;
}

}  // namespace takeoff::pipeline
