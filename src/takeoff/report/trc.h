#pragma once

// OpenSim marker trajectories (.trc, "PathFileType 4 (X/Y/Z)"): the 17
// keypoints of every frame, one marker each, named as in docs/formats.md.
//
// Layout (tab separated), as OpenSim's TRCFileAdapter reads it:
//   PathFileType  4  (X/Y/Z)  <file name>
//   DataRate CameraRate NumFrames NumMarkers Units OrigDataRate OrigDataStartFrame OrigNumFrames
//   <fps> <fps> <frames> 17 m <fps> 1 <frames>
//   Frame#  Time  pelvis    l_hip  ...   (each name followed by two empty cells)
//                 X1 Y1 Z1  X2 Y2 Z2 ...
//   <blank line>
//   1  0.000000  x y z ...
// Frame# counts from 1 (frame k of the video is row k+1), Time is k / fps.
// Coordinates are OpenSim's (Y up): X = world x, Y = world z, Z = -world y
// (a rotation of the formats.md world frame, so lengths and handedness are
// kept). A frame without a usable pose has empty marker cells, OpenSim's
// missing-marker convention: nothing is invented.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "takeoff/io/analysis_file.h"

namespace takeoff::report {

// OpenSim's Y-up frame from the formats.md world frame (see above).
Eigen::Vector3d OpenSimFromWorld(const Eigen::Vector3d& point_in_world);
// Inverse of OpenSimFromWorld.
Eigen::Vector3d WorldFromOpenSim(const Eigen::Vector3d& point_in_opensim);

// The contents of a .trc file, as read back.
struct TrcFile {
  std::string file_name;             // 4th field of the first line
  double data_rate = 0.0;            // DataRate, Hz
  double camera_rate = 0.0;          // CameraRate, Hz
  int num_frames = 0;                // NumFrames
  int num_markers = 0;               // NumMarkers
  std::string units;                 // Units ("m")
  double orig_data_rate = 0.0;       // OrigDataRate
  int orig_data_start_frame = 0;     // OrigDataStartFrame
  int orig_num_frames = 0;           // OrigNumFrames
  std::vector<std::string> markers;  // marker names
  std::vector<int> frame_numbers;    // Frame# column
  std::vector<double> times_s;       // Time column
  // positions[row][marker], OpenSim frame; nullopt for an empty (missing) cell.
  std::vector<std::vector<std::optional<Eigen::Vector3d>>> positions;
};

// The .trc text of the analysis' keypoints; `file_name` goes into the header.
// Throws InputError when the analysis has no fps.
std::string TrcText(const io::AnalysisFile& analysis, const std::string& file_name);

// Writes the .trc atomically (its file name goes into the header).
void WriteTrc(const std::string& path, const io::AnalysisFile& analysis);

// Parses .trc text; throws InputError naming `label` and the line when a
// header field or a row does not follow the layout above.
TrcFile ParseTrc(const std::string& text, const std::string& label);

}  // namespace takeoff::report
