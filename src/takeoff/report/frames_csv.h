#pragma once

// frames.csv: one row per frame of the analysis, the motion vector
// (motion/motion_vector.h) with its first and second time derivatives, for
// spreadsheets. Columns (docs/report.md lists them all):
//   frame, time_s, status, confidence, phase,
//   then per channel <name>_<unit>, <name>_vel_<unit>ps, <name>_acc_<unit>ps2,
// for the 14 reported joint angles (deg), the root (pelvis) position (m), the
// root orientation as a rotation vector (deg), the centre of mass (m) and
// the principal axis tilt angles alpha and beta (deg).
// Values are the Savitzky–Golay fit the derivatives come from; a cell is
// empty where the value is unavailable (a lost frame, a derivative too near
// a gap). Comma separated, '.' decimal point, one header line.

#include <string>

#include "takeoff/io/analysis_file.h"
#include "takeoff/motion/savitzky_golay.h"

namespace takeoff::report {

// Options of FramesCsvText().
struct FramesCsvOptions {
  SavitzkyGolayFilter::Options smoothing;  // the differentiator of the motion vector
  void Check() const { smoothing.Check(); }
};

// The column names of frames.csv, in order.
std::vector<std::string> FramesCsvColumns();

// The text of frames.csv. Throws InputError when the analysis has no fps.
std::string FramesCsvText(const io::AnalysisFile& analysis, const FramesCsvOptions& options = {});

// Writes frames.csv atomically.
void WriteFramesCsv(const std::string& path, const io::AnalysisFile& analysis,
                    const FramesCsvOptions& options = {});

}  // namespace takeoff::report
