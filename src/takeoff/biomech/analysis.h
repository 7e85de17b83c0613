#pragma once

// The whole biomechanics stage for one series: foot contact, jumps and
// their metrics, phases. The what-if analysis needs each jump's goal (from
// its skill) and is run per jump by the caller (what_if.h).

#include <string>
#include <vector>

#include "takeoff/biomech/contact.h"
#include "takeoff/biomech/jump_metrics.h"
#include "takeoff/biomech/phases.h"
#include "takeoff/motion/body_sample.h"

namespace takeoff {

// Options of AnalyzeJumps().
struct JumpAnalysisOptions {
  FootContactOptions contact;  // foot contact detection
  JumpMetricsOptions metrics;  // flights and their metrics
  PhaseOptions phases;         // phase labelling
  void Check() const;          // throws InvalidOptions naming the field
};

// Result and summary of AnalyzeJumps().
struct JumpAnalysis {
  bool success = false;            // false only when no frame was valid
  std::string message;             // one line: what was found, or why nothing was
  int num_frames = 0;              // frames in the series
  int num_valid_frames = 0;        // frames that were not lost
  FootContactSeries contact;       // per-frame contact
  PhaseLabels phases;              // per-frame phases
  std::vector<JumpMetrics> jumps;  // in time order
  double elapsed_s = 0.0;          // wall time of the analysis
};

// Runs contact detection, jump measurement and phase labelling. Throws
// InvalidOptions on bad options or fps <= 0.
JumpAnalysis AnalyzeJumps(const BodySeries& series, const JumpAnalysisOptions& options);

}  // namespace takeoff
