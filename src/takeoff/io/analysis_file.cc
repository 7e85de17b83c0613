#include "takeoff/io/analysis_file.h"

#include <cmath>
#include <limits>

#include "takeoff/core/error.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/io/camera_json.h"
#include "takeoff/io/json_cursor.h"

namespace takeoff::io {
namespace {

using internal::Json;
using internal::JsonCursor;

constexpr std::array<std::string_view, 2> kFormatNames = {"takeoff-analysis", "takeoff-truth"};
constexpr std::array<std::string_view, 3> kStatusNames = {"initialising", "tracked", "lost"};
constexpr int64_t kMaxFrames = 1'000'000'000;
constexpr double kHuge = std::numeric_limits<double>::max();

template <size_t N>
std::string OneOf(const std::array<std::string_view, N>& names) {
  std::string text = "one of ";
  for (size_t i = 0; i < N; ++i) {
    if (i > 0) text += i + 1 == N ? " or " : ", ";
    // Appended piecewise: `"\"" + std::string(...)` trips GCC 12's false
    // -Wrestrict (GCC bug 105329).
    text += '"';
    text += names[i];
    text += '"';
  }
  return text;
}

// Index of the cursor's string in `names`, or a failure listing them.
template <size_t N>
size_t NameIndex(const JsonCursor& cursor, const std::array<std::string_view, N>& names) {
  if (cursor.value().is_string()) {
    const std::string& s = cursor.value().get_ref<const std::string&>();
    for (size_t i = 0; i < N; ++i) {
      if (names[i] == s) return i;
    }
  }
  cursor.Fail(OneOf(names));
}

template <int N>
Eigen::Matrix<double, N, 1> ReadVector(const JsonCursor& cursor, const std::string& what) {
  cursor.ExpectArraySize(N, what);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = cursor.Element(static_cast<size_t>(i)).Number();
  return v;
}

template <int N>
std::optional<std::array<Eigen::Matrix<double, N, 1>, kNumKeypoints>> ReadKeypoints(
    const JsonCursor& frame, std::string_view key) {
  const auto cursor = frame.OptionalField(key);
  if (!cursor) return std::nullopt;
  cursor->ExpectArraySize(kNumKeypoints, N == 2 ? "pairs" : "triples");
  std::array<Eigen::Matrix<double, N, 1>, kNumKeypoints> points;
  for (size_t i = 0; i < static_cast<size_t>(kNumKeypoints); ++i) {
    points[i] = ReadVector<N>(cursor->Element(i), "numbers");
  }
  return points;
}

VideoRecord ReadVideo(const JsonCursor& c) {
  c.ExpectObject();
  VideoRecord video;
  video.path = c.Field("path").String();
  video.fps = c.Field("fps").PositiveNumber(10000.0);
  video.width = static_cast<int>(c.Field("width").Integer(1, kMaxImageSide));
  video.height = static_cast<int>(c.Field("height").Integer(1, kMaxImageSide));
  video.frames = c.Field("frames").Integer(0, kMaxFrames);
  return video;
}

AthleteRecord ReadAthlete(const JsonCursor& c) {
  c.ExpectObject();
  AthleteRecord athlete;
  athlete.height_m = c.Field("height_m").PositiveNumber(3.0);
  athlete.mass_kg = c.Field("mass_kg").PositiveNumber(500.0);
  athlete.sex = static_cast<Sex>(NameIndex(c.Field("sex"), kSexNames));
  return athlete;
}

void ReadKeypointNames(const JsonCursor& c) {
  c.ExpectArraySize(kNumKeypoints, "keypoint names");
  for (size_t i = 0; i < static_cast<size_t>(kNumKeypoints); ++i) {
    const JsonCursor name = c.Element(i);
    if (!name.value().is_string() || name.value().get_ref<const std::string&>() != kKeypointNames[i]) {
      std::string expected = "\"";  // built piecewise, see OneOf
      expected += kKeypointNames[i];
      expected += "\" (formats.md keypoint order)";
      name.Fail(expected);
    }
  }
}

FrameRecord ReadFrame(const JsonCursor& c) {
  c.ExpectObject();
  FrameRecord f;
  f.frame = c.Field("frame").Integer(0, kMaxFrames);
  f.time_s = c.Field("time_s").Number();
  f.status = static_cast<FrameStatus>(NameIndex(c.Field("status"), kStatusNames));
  f.confidence = c.Field("confidence").NumberIn(0.0, 1.0);
  f.keypoints_2d = ReadKeypoints<2>(c, "keypoints_2d");
  f.keypoints_3d = ReadKeypoints<3>(c, "keypoints_3d");
  if (const auto com = c.OptionalField("com")) f.com = ReadVector<3>(*com, "numbers");
  if (const auto axis = c.OptionalField("principal_axis")) {
    f.principal_axis = ReadVector<3>(*axis, "numbers");
    if (std::abs(f.principal_axis->norm() - 1.0) > 0.01) axis->Fail("a unit vector");
  }
  f.phase = static_cast<Phase>(NameIndex(c.Field("phase"), kPhaseNames));
  if (const auto angles = c.OptionalField("joint_angles_deg")) {
    angles->ExpectObject();
    for (const auto& item : angles->value().items()) {
      f.joint_angles_deg[item.key()] = angles->Field(item.key()).Number();
    }
  }
  return f;
}

WhatIfRecord ReadWhatIf(const JsonCursor& c) {
  c.ExpectObject();
  WhatIfRecord w;
  w.takeoff_angle_deg = c.Field("takeoff_angle_deg").NumberIn(-90.0, 90.0);
  w.height_m = c.Field("height_m").Number();
  w.distance_m = c.Field("distance_m").Number();
  w.flight_time_s = c.Field("flight_time_s").NumberIn(0.0, kHuge);
  if (const auto turn = c.OptionalField("somersault_deg")) w.somersault_deg = turn->Number();
  return w;
}

JumpRecord ReadJump(const JsonCursor& c) {
  c.ExpectObject();
  JumpRecord j;
  j.skill = static_cast<Skill>(NameIndex(c.Field("skill"), kSkillNames));
  j.skill_confidence = c.Field("skill_confidence").NumberIn(0.0, 1.0);
  j.start_frame = c.Field("start_frame").Integer(0, kMaxFrames);
  j.takeoff_frame = c.Field("takeoff_frame").Integer(j.start_frame, kMaxFrames);
  j.landing_frame = c.Field("landing_frame").Integer(j.takeoff_frame, kMaxFrames);
  j.end_frame = c.Field("end_frame").Integer(j.landing_frame, kMaxFrames);
  j.takeoff_time_s = c.Field("takeoff_time_s").Number();
  j.landing_time_s = c.Field("landing_time_s").NumberIn(j.takeoff_time_s, kHuge);
  j.flight_time_s = c.Field("flight_time_s").NumberIn(0.0, kHuge);
  j.takeoff_velocity_mps = ReadVector<3>(c.Field("takeoff_velocity_mps"), "numbers");
  j.takeoff_speed_mps = c.Field("takeoff_speed_mps").NumberIn(0.0, kHuge);
  j.takeoff_angle_deg = c.Field("takeoff_angle_deg").NumberIn(-90.0, 90.0);
  j.height_m = c.Field("height_m").Number();
  j.height_from_flight_time_m = c.Field("height_from_flight_time_m").Number();
  j.com_peak_height_m = c.Field("com_peak_height_m").Number();
  j.distance_m = c.Field("distance_m").Number();
  j.somersault_deg = c.Field("somersault_deg").Number();
  j.twist_deg = c.Field("twist_deg").Number();
  j.max_split_deg = c.Field("max_split_deg").NumberIn(0.0, 360.0);
  j.base_of_support_at_takeoff_m = c.Field("base_of_support_at_takeoff_m").NumberIn(0.0, kHuge);
  if (const auto what_if = c.OptionalField("what_if")) {
    const size_t n = what_if->ArraySize();
    for (size_t i = 0; i < n; ++i) j.what_if.push_back(ReadWhatIf(what_if->Element(i)));
  }
  if (const auto rows = c.OptionalField("what_if_tradeoff")) {
    const size_t n = rows->ArraySize();
    for (size_t i = 0; i < n; ++i) {
      const JsonCursor row = rows->Element(i);
      j.what_if_tradeoff.push_back(
          {ReadWhatIf(row), row.Field("speed_mps").NumberIn(0.0, kHuge)});
    }
  }
  if (const auto advice = c.OptionalField("advice")) j.advice = advice->String();
  if (const auto angle = c.OptionalField("optimum_angle_deg")) {
    j.optimum_angle_deg = angle->NumberIn(-90.0, 90.0);
  }
  if (const auto lost = c.OptionalField("rests_on_lost_frames")) {
    if (!lost->value().is_boolean()) lost->Fail("true or false");
    j.rests_on_lost_frames = lost->value().get<bool>();
  }
  if (const auto lost = c.OptionalField("num_lost_flight_frames")) {
    j.num_lost_flight_frames = lost->Integer(0, kMaxFrames);
  }
  if (const auto low = c.OptionalField("low_confidence")) {
    if (!low->value().is_boolean()) low->Fail("true or false");
    j.low_confidence = low->value().get<bool>();
  }
  if (const auto frames = c.OptionalField("low_confidence_frames")) {
    const size_t n = frames->ArraySize();
    for (size_t i = 0; i < n; ++i) {
      j.low_confidence_frames.push_back(frames->Element(i).Integer(0, kMaxFrames));
    }
  }
  if (const auto reasons = c.OptionalField("low_confidence_reasons")) {
    const size_t n = reasons->ArraySize();
    for (size_t i = 0; i < n; ++i) j.low_confidence_reasons.push_back(reasons->Element(i).String());
  }
  if (const auto rotation = c.OptionalField("rotation")) {
    rotation->ExpectObject();
    for (const auto& item : rotation->value().items()) {
      j.rotation[item.key()] = rotation->Field(item.key()).Number();
    }
  }
  return j;
}

AnalysisFile ReadAnalysis(const JsonCursor& root) {
  root.ExpectObject();
  AnalysisFile a;
  a.format = static_cast<AnalysisFormat>(NameIndex(root.Field("format"), kFormatNames));
  const JsonCursor version = root.Field("version");
  if (!version.value().is_number_integer() || version.value() != 1) {
    version.Fail("1 (the only version this program reads)");
  }
  a.version = 1;
  a.video = ReadVideo(root.Field("video"));
  const JsonCursor camera = root.Field("camera");
  a.camera = internal::CameraFromJson(camera);
  if (!a.camera.pose) camera.Field("pose");  // throws "... .camera.pose is missing"
  a.athlete = ReadAthlete(root.Field("athlete"));
  ReadKeypointNames(root.Field("keypoints"));
  const JsonCursor frames = root.Field("frames");
  const size_t num_frames = frames.ArraySize();
  a.frames.reserve(num_frames);
  for (size_t i = 0; i < num_frames; ++i) {
    a.frames.push_back(ReadFrame(frames.Element(i)));
    if (i > 0 && a.frames[i].frame <= a.frames[i - 1].frame) {
      frames.Element(i).Field("frame").Fail("greater than the previous frame's " +
                                            std::to_string(a.frames[i - 1].frame));
    }
  }
  const JsonCursor jumps = root.Field("jumps");
  const size_t num_jumps = jumps.ArraySize();
  for (size_t i = 0; i < num_jumps; ++i) a.jumps.push_back(ReadJump(jumps.Element(i)));
  return a;
}

template <typename Vector>
Json VectorToJson(const Vector& v) {
  Json j = Json::array();
  for (int i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

template <typename Points>
Json KeypointsToJson(const std::optional<Points>& points) {
  if (!points) return nullptr;
  Json j = Json::array();
  for (const auto& p : *points) j.push_back(VectorToJson(p));
  return j;
}

template <typename Vector>
Json OptionalVectorToJson(const std::optional<Vector>& v) {
  return v ? VectorToJson(*v) : Json(nullptr);
}

Json FrameToJson(const FrameRecord& f) {
  Json j = Json::object();
  j["frame"] = f.frame;
  j["time_s"] = f.time_s;
  j["status"] = FrameStatusName(f.status);
  j["confidence"] = f.confidence;
  j["keypoints_2d"] = KeypointsToJson(f.keypoints_2d);
  j["keypoints_3d"] = KeypointsToJson(f.keypoints_3d);
  j["com"] = OptionalVectorToJson(f.com);
  j["principal_axis"] = OptionalVectorToJson(f.principal_axis);
  j["phase"] = PhaseName(f.phase);
  Json angles = Json::object();
  for (const auto& [name, value] : f.joint_angles_deg) angles[name] = value;
  j["joint_angles_deg"] = angles;
  return j;
}

Json WhatIfToJson(const WhatIfRecord& w) {
  Json row{{"takeoff_angle_deg", w.takeoff_angle_deg},
           {"height_m", w.height_m},
           {"distance_m", w.distance_m},
           {"flight_time_s", w.flight_time_s}};
  if (w.somersault_deg) row["somersault_deg"] = *w.somersault_deg;
  return row;
}

Json JumpToJson(const JumpRecord& jump) {
  Json j = Json::object();
  j["skill"] = SkillName(jump.skill);
  j["skill_confidence"] = jump.skill_confidence;
  j["start_frame"] = jump.start_frame;
  j["takeoff_frame"] = jump.takeoff_frame;
  j["landing_frame"] = jump.landing_frame;
  j["end_frame"] = jump.end_frame;
  j["takeoff_time_s"] = jump.takeoff_time_s;
  j["landing_time_s"] = jump.landing_time_s;
  j["flight_time_s"] = jump.flight_time_s;
  j["takeoff_velocity_mps"] = VectorToJson(jump.takeoff_velocity_mps);
  j["takeoff_speed_mps"] = jump.takeoff_speed_mps;
  j["takeoff_angle_deg"] = jump.takeoff_angle_deg;
  j["height_m"] = jump.height_m;
  j["height_from_flight_time_m"] = jump.height_from_flight_time_m;
  j["com_peak_height_m"] = jump.com_peak_height_m;
  j["distance_m"] = jump.distance_m;
  j["somersault_deg"] = jump.somersault_deg;
  j["twist_deg"] = jump.twist_deg;
  j["max_split_deg"] = jump.max_split_deg;
  j["base_of_support_at_takeoff_m"] = jump.base_of_support_at_takeoff_m;
  Json what_if = Json::array();
  for (const WhatIfRecord& w : jump.what_if) {
    what_if.push_back(WhatIfToJson(w));
  }
  j["what_if"] = what_if;
  if (!jump.what_if_tradeoff.empty()) {
    Json rows = Json::array();
    for (const TradeoffWhatIfRecord& r : jump.what_if_tradeoff) {
      Json row = WhatIfToJson(r.outcome);
      row["speed_mps"] = r.speed_mps;
      rows.push_back(row);
    }
    j["what_if_tradeoff"] = rows;
  }
  if (jump.advice) j["advice"] = *jump.advice;
  if (jump.optimum_angle_deg) j["optimum_angle_deg"] = *jump.optimum_angle_deg;
  if (jump.rests_on_lost_frames) j["rests_on_lost_frames"] = *jump.rests_on_lost_frames;
  if (jump.num_lost_flight_frames) j["num_lost_flight_frames"] = *jump.num_lost_flight_frames;
  if (jump.low_confidence) {
    j["low_confidence"] = *jump.low_confidence;
    j["low_confidence_frames"] = jump.low_confidence_frames;
    j["low_confidence_reasons"] = jump.low_confidence_reasons;
  }
  if (!jump.rotation.empty()) {
    Json rotation = Json::object();
    for (const auto& [name, value] : jump.rotation) rotation[name] = value;
    j["rotation"] = rotation;
  }
  return j;
}

std::string Compact(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

// Label of the write-side checks' messages.
const std::string kToWrite = "analysis to write";

// What we write must be what we read: parses `text`, one piece of the file,
// and runs the reader's `read` on it as if it stood at `path` (".frames[3]").
// NaN (written as null) and out-of-range values are bugs of the caller,
// caught here rather than by the next reader.
template <typename Read>
void CheckPiece(const std::string& text, std::string path, Read read) {
  try {
    const Json piece = internal::ParseJsonText(text, kToWrite);
    read(JsonCursor::AtPath(piece, kToWrite, std::move(path)));
  } catch (const InputError& e) {
    throw LogicError(std::string("refusing to write an invalid analysis: ") + e.what());
  }
}

// Emits the text of `a` to `out(std::string_view)` piece by piece (the header,
// then one frame or one jump at a time), each piece checked by the reader
// (CheckPiece) before it is emitted: memory holds one frame's text, never the
// whole file's. One frame and one jump per line: readable, diffable, and far
// smaller than a fully indented dump.
template <typename Out>
void EmitAnalysis(const AnalysisFile& a, Out&& out) {
  if (a.version != 1) {
    throw LogicError("refusing to write an invalid analysis: " + kToWrite +
                     ": .version must be 1 (the only version this program reads), got " +
                     std::to_string(a.version));
  }
  Json keypoints = Json::array();
  for (const std::string_view name : kKeypointNames) keypoints.push_back(name);
  const std::string video = Compact(Json{{"path", a.video.path},     {"fps", a.video.fps},
                                         {"width", a.video.width},   {"height", a.video.height},
                                         {"frames", a.video.frames}});
  CheckPiece(video, ".video", [](const JsonCursor& c) { ReadVideo(c); });
  const std::string camera = Compact(internal::CameraToJson(a.camera));
  CheckPiece(camera, ".camera", [](const JsonCursor& c) {
    if (!internal::CameraFromJson(c).pose) c.Field("pose");  // throws "... .camera.pose is missing"
  });
  const std::string athlete = Compact(Json{{"height_m", a.athlete.height_m},
                                           {"mass_kg", a.athlete.mass_kg},
                                           {"sex", SexName(a.athlete.sex)}});
  CheckPiece(athlete, ".athlete", [](const JsonCursor& c) { ReadAthlete(c); });
  out("{\n");
  out("  \"format\": " + Compact(AnalysisFormatName(a.format)) + ",\n");
  out("  \"version\": " + std::to_string(a.version) + ",\n");
  out("  \"video\": " + video + ",\n");
  out("  \"camera\": " + camera + ",\n");
  out("  \"athlete\": " + athlete + ",\n");
  out("  \"keypoints\": " + Compact(keypoints) + ",\n");
  out("  \"frames\": [");
  std::optional<int64_t> previous_frame;
  for (size_t i = 0; i < a.frames.size(); ++i) {
    const std::string frame = Compact(FrameToJson(a.frames[i]));
    CheckPiece(frame, ".frames[" + std::to_string(i) + "]", [&](const JsonCursor& c) {
      const int64_t number = ReadFrame(c).frame;
      if (previous_frame && number <= *previous_frame) {
        c.Field("frame").Fail("greater than the previous frame's " + std::to_string(*previous_frame));
      }
      previous_frame = number;
    });
    out(i == 0 ? "\n    " : ",\n    ");
    out(frame);
  }
  out(a.frames.empty() ? "],\n" : "\n  ],\n");
  out("  \"jumps\": [");
  for (size_t i = 0; i < a.jumps.size(); ++i) {
    const std::string jump = Compact(JumpToJson(a.jumps[i]));
    CheckPiece(jump, ".jumps[" + std::to_string(i) + "]", [](const JsonCursor& c) { ReadJump(c); });
    out(i == 0 ? "\n    " : ",\n    ");
    out(jump);
  }
  out(a.jumps.empty() ? "]\n" : "\n  ]\n");
  out("}\n");
}

}  // namespace

std::string_view AnalysisFormatName(AnalysisFormat format) {
  return kFormatNames.at(static_cast<size_t>(format));
}

std::string_view FrameStatusName(FrameStatus status) {
  return kStatusNames.at(static_cast<size_t>(status));
}

AnalysisFile ParseAnalysisJson(std::string_view text, const std::string& label) {
  const Json root = internal::ParseJsonText(text, label);
  return ReadAnalysis(JsonCursor(root, label));
}

AnalysisFile ReadAnalysisFile(const std::string& path) {
  return ParseAnalysisJson(ReadWholeFile(path, "analysis file"), path);
}

std::string AnalysisToJsonText(const AnalysisFile& a) {
  std::string text;
  EmitAnalysis(a, [&text](std::string_view piece) { text += piece; });
  return text;
}

void WriteAnalysisFile(const std::string& path, const AnalysisFile& analysis) {
  // Streamed to the temporary file that becomes `path` only when complete and
  // checked (atomic_file.h); an invalid piece throws before the rename, and
  // AtomicFile's destructor removes what was written.
  // A block is written out before a piece would overflow it, so the buffer
  // never regrows; a piece longer than a block goes out directly.
  constexpr size_t kBlockBytes = 1 << 20;
  AtomicFile file(path);
  std::string buffer;
  buffer.reserve(kBlockBytes);
  EmitAnalysis(analysis, [&](std::string_view piece) {
    if (buffer.size() + piece.size() > kBlockBytes) {
      file.Write(buffer);
      buffer.clear();
    }
    if (piece.size() >= kBlockBytes) {
      file.Write(piece);
    } else {
      buffer += piece;
    }
  });
  file.Write(buffer);
  file.Commit();
}

}  // namespace takeoff::io
