#include "takeoff/io/bvh.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <sys/stat.h>

#include "takeoff/core/error.h"

namespace takeoff::io {
namespace {

// Splits BVH text into whitespace-separated tokens, remembering each line.
class Tokenizer {
 public:
  Tokenizer(const std::string& text, std::string name) : text_(text), name_(std::move(name)) {}

  bool AtEnd() {
    SkipSpace();
    return pos_ >= text_.size();
  }
  int line() const { return line_; }

  std::string Next(const char* what) {
    SkipSpace();
    if (pos_ >= text_.size()) Fail(std::string("unexpected end of file, expected ") + what);
    const size_t begin = pos_;
    while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
    return text_.substr(begin, pos_ - begin);
  }

  void Expect(const std::string& token) {
    const std::string got = Next(token.c_str());
    if (got != token) Fail("expected '" + token + "', got '" + got + "'");
  }

  double Number(const char* what) {
    const std::string token = Next(what);
    return ToNumber(token, what);
  }

  double ToNumber(const std::string& token, const char* what) const {
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
      Fail(std::string("expected a number for ") + what + ", got '" + token + "'");
    }
    return value;
  }

  // The rest of the current line (for "Frame Time:" and data lines).
  std::string RestOfLine() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
    const size_t begin = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    std::string line = text_.substr(begin, pos_ - begin);
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
    }
    return line;
  }

  [[noreturn]] void Fail(const std::string& message) const {
    throw InputError(name_ + ":" + std::to_string(line_) + ": " + message);
  }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  void SkipSpace() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  const std::string& text_;
  std::string name_;
  size_t pos_ = 0;
  int line_ = 1;
};

BvhChannel ParseChannel(const std::string& token, const Tokenizer& tokens) {
  static const std::pair<const char*, BvhChannel> kNames[] = {
      {"Xposition", BvhChannel::kXposition}, {"Yposition", BvhChannel::kYposition},
      {"Zposition", BvhChannel::kZposition}, {"Xrotation", BvhChannel::kXrotation},
      {"Yrotation", BvhChannel::kYrotation}, {"Zrotation", BvhChannel::kZrotation}};
  for (const auto& [name, channel] : kNames) {
    if (token == name) return channel;
  }
  tokens.Fail("unknown channel '" + token + "'");
}

// Parses "JOINT name { OFFSET x y z CHANNELS n ... children }" recursively.
void ParseJoint(Tokenizer& tokens, int parent, std::string name, BvhMotion* motion, int depth) {
  if (depth > 64) tokens.Fail("hierarchy nested deeper than 64 joints");
  const int index = static_cast<int>(motion->joints.size());
  motion->joints.push_back(BvhJoint{});
  motion->joints[index].name = std::move(name);
  motion->joints[index].parent = parent;
  tokens.Expect("{");
  bool has_offset = false;
  for (;;) {
    const std::string token = tokens.Next("OFFSET, CHANNELS, JOINT, End or }");
    if (token == "}") break;
    if (token == "OFFSET") {
      Eigen::Vector3d offset;
      for (int i = 0; i < 3; ++i) offset[i] = tokens.Number("OFFSET");
      motion->joints[index].offset_units = offset;
      has_offset = true;
    } else if (token == "CHANNELS") {
      const double count = tokens.Number("CHANNELS count");
      if (count < 0 || count > 6 || count != std::floor(count)) {
        tokens.Fail("CHANNELS count must be 0..6");
      }
      motion->joints[index].first_channel = motion->num_channels;
      for (int i = 0; i < static_cast<int>(count); ++i) {
        motion->joints[index].channels.push_back(ParseChannel(tokens.Next("channel"), tokens));
      }
      motion->num_channels += static_cast<int>(count);
    } else if (token == "JOINT") {
      ParseJoint(tokens, index, tokens.Next("joint name"), motion, depth + 1);
    } else if (token == "End") {
      tokens.Expect("Site");
      const int end = static_cast<int>(motion->joints.size());
      ParseJoint(tokens, index, motion->joints[index].name + "_end", motion, depth + 1);
      motion->joints[end].end_site = true;
    } else {
      tokens.Fail("unexpected '" + token + "' in joint '" + motion->joints[index].name + "'");
    }
  }
  if (!has_offset) tokens.Fail("joint '" + motion->joints[index].name + "' has no OFFSET");
}

Eigen::Matrix3d ChannelRotation(BvhChannel channel, double angle_deg) {
  const double angle = angle_deg * M_PI / 180.0;
  switch (channel) {
    case BvhChannel::kXrotation:
      return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
    case BvhChannel::kYrotation:
      return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
    case BvhChannel::kZrotation:
      return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    default:
      return Eigen::Matrix3d::Identity();
  }
}

void WorldTransforms(const BvhMotion& motion, const double* values, double metres_per_unit,
                     std::vector<Eigen::Isometry3d>* world_from_joint) {
  world_from_joint->resize(motion.joints.size());
  for (size_t j = 0; j < motion.joints.size(); ++j) {
    const BvhJoint& joint = motion.joints[j];
    Eigen::Vector3d translation = joint.offset_units;
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const double value = values ? values[joint.first_channel + c] : 0.0;
      switch (joint.channels[c]) {
        case BvhChannel::kXposition: translation.x() += value; break;
        case BvhChannel::kYposition: translation.y() += value; break;
        case BvhChannel::kZposition: translation.z() += value; break;
        default: rotation = rotation * ChannelRotation(joint.channels[c], value); break;
      }
    }
    Eigen::Isometry3d parent_from_joint = Eigen::Isometry3d::Identity();
    parent_from_joint.linear() = rotation;
    parent_from_joint.translation() = translation * metres_per_unit;
    (*world_from_joint)[j] = joint.parent < 0
                                 ? parent_from_joint
                                 : (*world_from_joint)[joint.parent] * parent_from_joint;
  }
}

// Picks the unit that makes the rest pose's height closest to an adult's.
double DetectMetresPerUnit(const BvhMotion& motion) {
  std::vector<Eigen::Isometry3d> rest;
  WorldTransforms(motion, nullptr, 1.0, &rest);
  double lo = std::numeric_limits<double>::max();
  double hi = std::numeric_limits<double>::lowest();
  // The vertical axis is the one with the largest extent in the rest pose.
  Eigen::Vector3d min_corner = Eigen::Vector3d::Constant(lo);
  Eigen::Vector3d max_corner = Eigen::Vector3d::Constant(hi);
  for (const auto& t : rest) {
    min_corner = min_corner.cwiseMin(t.translation());
    max_corner = max_corner.cwiseMax(t.translation());
  }
  const double height_units = (max_corner - min_corner).maxCoeff();
  if (!(height_units > 0)) return 1.0;
  constexpr double kCandidates[] = {1.0, 0.01, 0.0254, 0.056444, 0.001};
  constexpr double kAdultJointSpan_m = 1.55;  // ankle-to-head-top span is ~0.9 of stature
  double best = 1.0;
  double best_error = std::numeric_limits<double>::max();
  for (double scale : kCandidates) {
    const double error = std::abs(std::log(height_units * scale / kAdultJointSpan_m));
    if (error < best_error) {
      best_error = error;
      best = scale;
    }
  }
  return best;
}

}  // namespace

int BvhMotion::FindJoint(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void BvhReadOptions::Check() const {
  CheckOption(std::isfinite(metres_per_unit), "metres_per_unit", metres_per_unit,
              "metres_per_unit is finite");
}

BvhMotion ParseBvh(const std::string& text, const std::string& name,
                   const BvhReadOptions& options) {
  options.Check();
  Tokenizer tokens(text, name);
  BvhMotion motion;
  if (tokens.AtEnd()) throw InputError(name + ": empty BVH file");
  tokens.Expect("HIERARCHY");
  tokens.Expect("ROOT");
  ParseJoint(tokens, -1, tokens.Next("root name"), &motion, 0);
  if (motion.num_channels == 0) tokens.Fail("hierarchy has no channels");
  tokens.Expect("MOTION");
  tokens.Expect("Frames:");
  const double declared = tokens.Number("Frames");
  if (declared < 0) tokens.Fail("Frames must not be negative");
  tokens.Expect("Frame");
  tokens.Expect("Time:");
  motion.frame_time_s = tokens.Number("Frame Time");
  if (!(motion.frame_time_s > 0 && motion.frame_time_s < 10)) {
    tokens.Fail("Frame Time must be a positive number of seconds");
  }
  tokens.RestOfLine();

  std::vector<double> row;
  row.reserve(motion.num_channels);
  motion.values.reserve(static_cast<size_t>(std::min(declared, 1e6)) * motion.num_channels);
  while (!tokens.AtEnd()) {
    const int line = tokens.line();
    std::istringstream fields(tokens.RestOfLine());
    row.clear();
    std::string token;
    while (fields >> token) row.push_back(tokens.ToNumber(token, "a channel value"));
    if (row.empty()) continue;
    if (static_cast<int>(row.size()) != motion.num_channels) {
      if (tokens.AtEnd()) {
        motion.warnings.push_back("last data line (line " + std::to_string(line) + ") has " +
                                  std::to_string(row.size()) + " of " +
                                  std::to_string(motion.num_channels) + " values; dropped");
        break;
      }
      throw InputError(name + ":" + std::to_string(line) + ": data line has " +
                       std::to_string(row.size()) + " values, expected " +
                       std::to_string(motion.num_channels));
    }
    motion.values.insert(motion.values.end(), row.begin(), row.end());
    ++motion.num_frames;
  }
  if (motion.num_frames == 0) throw InputError(name + ": BVH file has no frames of motion");
  if (motion.num_frames != static_cast<int>(declared)) {
    motion.warnings.push_back("header says Frames: " + std::to_string(static_cast<long>(declared)) +
                              " but the file holds " + std::to_string(motion.num_frames) +
                              "; using the data");
  }
  motion.metres_per_unit =
      options.metres_per_unit > 0 ? options.metres_per_unit : DetectMetresPerUnit(motion);
  return motion;
}

BvhMotion ReadBvh(const std::string& path, const BvhReadOptions& options) {
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) throw InputError("cannot open BVH '" + path + "': no such file");
  if (S_ISDIR(info.st_mode)) throw InputError("cannot open BVH '" + path + "': is a directory");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError("cannot open BVH '" + path + "': permission denied");
  std::ostringstream contents;
  contents << file.rdbuf();
  return ParseBvh(contents.str(), path, options);
}

void BvhWorldTransforms(const BvhMotion& motion, int frame,
                        std::vector<Eigen::Isometry3d>* world_from_joint) {
  if (frame >= motion.num_frames) {
    throw UsageError("BVH frame " + std::to_string(frame) + " out of range 0.." +
                     std::to_string(motion.num_frames - 1));
  }
  WorldTransforms(motion, frame < 0 ? nullptr : motion.Frame(frame), motion.metres_per_unit,
                  world_from_joint);
}

}  // namespace takeoff::io
