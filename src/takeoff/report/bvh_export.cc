#include "takeoff/report/bvh_export.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string_view>
#include <vector>

#include "takeoff/core/error.h"
#include "takeoff/core/statistics.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/report/analysis_series.h"
#include "takeoff/report/streamed_text.h"
#include "takeoff/report/trc.h"

namespace takeoff::report {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr int kNone = -1;

// How a joint's rotation is found each frame.
enum class Orient {
  kFrame,    // from its lateral pair and an up keypoint (pelvis, neck)
  kSwing,    // turns the parent's frame so the bone to `child` points at it
  kInherit,  // no rotation of its own (leaves)
};

struct JointSpec {
  const char* name;
  int parent;         // index in kJoints, kNone for the root
  int keypoint;       // the keypoint at the joint, for helpers their parent's
  Vector3d rest_dir;  // direction of the offset from the parent, rest pose
  Orient orient;
  int child_keypoint;  // kSwing: the keypoint the bone points to
};

constexpr int K(Keypoint k) { return static_cast<int>(k); }

// Order: parents before children (the BVH nesting is written from it).
const std::vector<JointSpec>& Joints() {
  static const std::vector<JointSpec> joints = {
      {"pelvis", kNone, K(Keypoint::kPelvis), Vector3d::Zero(), Orient::kFrame, kNone},  // 0
      {"l_hip", 0, K(Keypoint::kLeftHip), Vector3d::UnitX(), Orient::kSwing,
       K(Keypoint::kLeftKnee)},
      {"l_knee", 1, K(Keypoint::kLeftKnee), -Vector3d::UnitY(), Orient::kSwing,
       K(Keypoint::kLeftAnkle)},
      {"l_ankle", 2, K(Keypoint::kLeftAnkle), -Vector3d::UnitY(), Orient::kSwing,
       K(Keypoint::kLeftToe)},
      {"l_toe", 3, K(Keypoint::kLeftToe), Vector3d::UnitZ(), Orient::kInherit, kNone},
      {"r_hip", 0, K(Keypoint::kRightHip), -Vector3d::UnitX(), Orient::kSwing,
       K(Keypoint::kRightKnee)},
      {"r_knee", 5, K(Keypoint::kRightKnee), -Vector3d::UnitY(), Orient::kSwing,
       K(Keypoint::kRightAnkle)},
      {"r_ankle", 6, K(Keypoint::kRightAnkle), -Vector3d::UnitY(), Orient::kSwing,
       K(Keypoint::kRightToe)},
      {"r_toe", 7, K(Keypoint::kRightToe), Vector3d::UnitZ(), Orient::kInherit, kNone},
      {"spine", 0, K(Keypoint::kPelvis), Vector3d::Zero(), Orient::kSwing,
       K(Keypoint::kNeck)},                                                       // 9
      {"neck", 9, K(Keypoint::kNeck), Vector3d::UnitY(), Orient::kFrame, kNone},  // 10
      {"skull", 10, K(Keypoint::kNeck), Vector3d::Zero(), Orient::kSwing,
       K(Keypoint::kHead)},  // 11
      {"head", 11, K(Keypoint::kHead), Vector3d::UnitY(), Orient::kInherit, kNone},
      {"l_shoulder", 10, K(Keypoint::kLeftShoulder), Vector3d::UnitX(), Orient::kSwing,
       K(Keypoint::kLeftElbow)},
      {"l_elbow", 13, K(Keypoint::kLeftElbow), -Vector3d::UnitY(), Orient::kSwing,
       K(Keypoint::kLeftWrist)},
      {"l_wrist", 14, K(Keypoint::kLeftWrist), -Vector3d::UnitY(), Orient::kInherit, kNone},
      {"r_shoulder", 10, K(Keypoint::kRightShoulder), -Vector3d::UnitX(), Orient::kSwing,
       K(Keypoint::kRightElbow)},
      {"r_elbow", 16, K(Keypoint::kRightElbow), -Vector3d::UnitY(), Orient::kSwing,
       K(Keypoint::kRightWrist)},
      {"r_wrist", 17, K(Keypoint::kRightWrist), -Vector3d::UnitY(), Orient::kInherit, kNone},
  };
  return joints;
}

// Rest direction of the bone from joint j to its child keypoint.
Vector3d ChildRestDir(int j) {
  const std::vector<JointSpec>& joints = Joints();
  for (const JointSpec& c : joints) {
    if (c.parent == j && c.keypoint == joints[j].child_keypoint) return c.rest_dir;
  }
  return Vector3d::UnitY();
}

// End-site offsets of the leaves, metres.
Vector3d EndSite(const JointSpec& joint) {
  if (joint.keypoint == K(Keypoint::kHead)) return {0.0, 0.10, 0.0};
  return joint.rest_dir * 0.05;
}

// Rotation whose columns are the lateral (rest +X), up (+Y) and forward (+Z)
// axes from a lateral vector and an up vector; nullopt when degenerate.
std::optional<Matrix3d> FrameFrom(const Vector3d& lateral, const Vector3d& up) {
  if (lateral.norm() < 1e-9) return std::nullopt;
  const Vector3d x = lateral.normalized();
  Vector3d y = up - up.dot(x) * x;
  if (y.norm() < 1e-9) return std::nullopt;
  y.normalize();
  Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = x.cross(y);
  return r;
}

std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6f", std::abs(value) < 5e-7 ? 0.0 : value);
  return buffer;
}

std::string Vec(const Vector3d& v) { return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()); }

// Global rotations of every joint for one pose (Y-up keypoints); `previous`
// supplies a rotation where the pose is degenerate.
void Rotations(const std::array<Vector3d, kNumKeypoints>& p, const std::vector<Matrix3d>& previous,
               std::vector<Matrix3d>* global) {
  const std::vector<JointSpec>& joints = Joints();
  global->resize(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) {
    const JointSpec& joint = joints[j];
    const Matrix3d parent = joint.parent == kNone ? Matrix3d::Identity() : (*global)[joint.parent];
    Matrix3d& g = (*global)[j];
    switch (joint.orient) {
      case Orient::kFrame: {
        const bool pelvis = joint.keypoint == K(Keypoint::kPelvis);
        const Vector3d lateral =
            pelvis ? p[K(Keypoint::kLeftHip)] - p[K(Keypoint::kRightHip)]
                   : p[K(Keypoint::kLeftShoulder)] - p[K(Keypoint::kRightShoulder)];
        const Vector3d up = pelvis ? p[K(Keypoint::kNeck)] - p[K(Keypoint::kPelvis)]
                                   : p[K(Keypoint::kHead)] - p[K(Keypoint::kNeck)];
        const std::optional<Matrix3d> frame = FrameFrom(lateral, up);
        g = frame ? *frame : previous[j];
        break;
      }
      case Orient::kSwing: {
        const Vector3d bone = p[joint.child_keypoint] - p[joint.keypoint];
        if (bone.norm() < 1e-9) {
          g = parent;
          break;
        }
        const Vector3d from = parent * ChildRestDir(static_cast<int>(j));
        g = Eigen::Quaterniond::FromTwoVectors(from, bone.normalized()).toRotationMatrix() * parent;
        break;
      }
      case Orient::kInherit:
        g = parent;
        break;
    }
  }
}

}  // namespace

std::vector<std::string> BvhExportJointNames() {
  std::vector<std::string> names;
  for (const JointSpec& joint : Joints()) names.emplace_back(joint.name);
  return names;
}

namespace {

// Emits the file to `out(std::string_view)`: the hierarchy, then one line per frame.
template <typename Out>
void EmitBvh(const io::AnalysisFile& analysis, Out& out) {
  const double fps = analysis.video.fps;
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw InputError("the analysis has no frame rate (video.fps = " + std::to_string(fps) + ")");
  }
  const FrameTable table(analysis);
  const std::vector<JointSpec>& joints = Joints();

  // Keypoints of each usable frame in the Y-up frame.
  using Pose = std::array<Vector3d, kNumKeypoints>;
  std::vector<std::optional<Pose>> poses(static_cast<size_t>(table.num_frames()));
  for (int64_t k = 0; k < table.num_frames(); ++k) {
    const io::FrameRecord* frame = table.at(k);
    if (frame == nullptr || !UsablePose(*frame)) continue;
    Pose pose;
    for (int m = 0; m < kNumKeypoints; ++m) pose[m] = OpenSimFromWorld((*frame->keypoints_3d)[m]);
    poses[static_cast<size_t>(k)] = pose;
  }
  const auto first =
      std::find_if(poses.begin(), poses.end(), [](const auto& p) { return p.has_value(); });
  if (first == poses.end()) throw InputError("no frame has a tracked 3D pose to export as BVH");

  // Bone lengths: median distance from the parent's keypoint.
  std::vector<double> length(joints.size(), 0.0);
  for (size_t j = 1; j < joints.size(); ++j) {
    const int from = joints[joints[j].parent].keypoint;
    const int to = joints[j].keypoint;
    if (from == to) continue;
    std::vector<double> samples;
    for (const auto& pose : poses) {
      if (pose) samples.push_back(((*pose)[to] - (*pose)[from]).norm());
    }
    length[j] = UpperMedian(samples);
  }

  std::string text = "HIERARCHY\n";
  // Writes joint j and its subtree at `depth`.
  const auto write_joint = [&](auto&& self, int j, int depth) -> void {
    const std::string indent(static_cast<size_t>(depth) * 2, ' ');
    const JointSpec& joint = joints[j];
    text += indent + (joint.parent == kNone ? "ROOT " : "JOINT ") + joint.name + "\n";
    text += indent + "{\n";
    text += indent + "  OFFSET " + Vec(joint.rest_dir * length[j]) + "\n";
    text +=
        indent + (joint.parent == kNone
                      ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                      : "  CHANNELS 3 Zrotation Xrotation Yrotation\n");
    bool leaf = true;
    for (size_t c = 0; c < joints.size(); ++c) {
      if (joints[c].parent == j) {
        leaf = false;
        self(self, static_cast<int>(c), depth + 1);
      }
    }
    if (leaf) {
      text += indent + "  End Site\n" + indent + "  {\n" + indent + "    OFFSET " +
              Vec(EndSite(joint)) + "\n" + indent + "  }\n";
    }
    text += indent + "}\n";
  };
  write_joint(write_joint, 0, 0);

  text += "MOTION\n";
  text += "Frames: " + std::to_string(table.num_frames()) + "\n";
  char frame_time[32];
  std::snprintf(frame_time, sizeof frame_time, "%.8f", 1.0 / fps);
  text += std::string("Frame Time: ") + frame_time + "\n";
  out(text);

  std::vector<Matrix3d> previous(joints.size(), Matrix3d::Identity());
  std::vector<Matrix3d> global;
  const Pose* held = &**first;
  for (int64_t k = 0; k < table.num_frames(); ++k) {
    if (poses[static_cast<size_t>(k)]) held = &*poses[static_cast<size_t>(k)];
    const Pose& pose = *held;
    Rotations(pose, previous, &global);
    std::string line = Vec(pose[K(Keypoint::kPelvis)]);
    for (size_t j = 0; j < joints.size(); ++j) {
      const Matrix3d parent =
          joints[j].parent == kNone ? Matrix3d::Identity() : global[joints[j].parent];
      const Matrix3d local = parent.transpose() * global[j];
      const Vector3d zxy = local.eulerAngles(2, 0, 1) * kDegPerRad;
      line += ' ';  // piecewise: `" " + std::string` trips GCC 12's false -Wrestrict
      line += Vec(zxy);
    }
    line += '\n';
    out(line);
    previous = global;
  }
}

}  // namespace

std::string BvhText(const io::AnalysisFile& analysis) {
  std::string text;
  auto append = [&text](std::string_view piece) { text += piece; };
  EmitBvh(analysis, append);
  return text;
}

void WriteBvh(const std::string& path, const io::AnalysisFile& analysis) {
  internal::StreamedText file(path);
  EmitBvh(analysis, file);
  file.Commit();
}

}  // namespace takeoff::report
