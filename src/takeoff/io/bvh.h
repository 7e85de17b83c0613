#pragma once

// Reader for BVH motion capture (Biovision Hierarchy), as the CMU database
// and most mocap tools write it.
//
// It survives the quirks of real files: CRLF line ends, tabs, any rotation
// order per joint, 3 or 6 channels on any joint, a `Frames:` count that
// disagrees with the data (the data wins and a warning says so), a last
// data line cut short (dropped, with a warning), and units other than metres
// (CMU's 0.056444 m per unit, centimetres, inches: detected from the rest
// pose's height or given explicitly).
//
// Conventions: a joint's local transform is
//   parent_from_joint = Translation(offset + position channels) * R1 * R2 * R3
// where R1..R3 are the rotation channels in the order they are listed (the
// standard BVH reading). The BVH world frame is kept as the file has it (the
// CMU files are Y up); retargeting to the takeoff world frame (Z up) is the
// caller's job.

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace takeoff::io {

// One channel of a BVH joint.
enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

// A joint of the hierarchy; end sites are joints with no channels.
struct BvhJoint {
  std::string name;               // "End Site" joints are named "<parent>_end"
  int parent = -1;                // index into BvhMotion::joints, -1 for the root
  Eigen::Vector3d offset_units;   // offset from the parent, in file units
  std::vector<BvhChannel> channels;
  int first_channel = 0;          // index of its first channel in a frame's values
  bool end_site = false;
};

// A whole BVH file.
struct BvhMotion {
  std::vector<BvhJoint> joints;        // parents come before children
  int num_channels = 0;                // values per frame
  int num_frames = 0;                  // frames actually read
  double frame_time_s = 0.0;
  double metres_per_unit = 1.0;        // scale applied by JointPositionsInMetres
  std::vector<double> values;          // num_frames * num_channels, row-major
  std::vector<std::string> warnings;   // quirks that were repaired

  // The values of frame `frame` (num_channels of them).
  const double* Frame(int frame) const { return values.data() + static_cast<size_t>(frame) * num_channels; }
  // Index of the joint called `name`, or -1.
  int FindJoint(const std::string& name) const;
};

// How to read a BVH file.
struct BvhReadOptions {
  // Metres per file unit; <= 0 detects it from the rest-pose height
  // (the scale among metres, centimetres, inches and CMU's 0.056444 m that
  // makes the figure closest to an adult's 1.7 m).
  double metres_per_unit = 0.0;
  void Check() const;
};

// Reads `path`. Throws takeoff::InputError naming the file and the line for
// anything that cannot be repaired (missing file, no HIERARCHY, bad numbers,
// no MOTION section, zero frames).
BvhMotion ReadBvh(const std::string& path, const BvhReadOptions& options = {});

// Parses BVH text (the contents of a file called `name` in messages).
BvhMotion ParseBvh(const std::string& text, const std::string& name,
                   const BvhReadOptions& options = {});

// World transforms (in the file's world frame, translations in metres) of
// every joint at frame `frame`; `world_from_joint` is resized to
// joints.size(). frame = -1 gives the rest pose (all channels zero).
void BvhWorldTransforms(const BvhMotion& motion, int frame,
                        std::vector<Eigen::Isometry3d>* world_from_joint);

}  // namespace takeoff::io
