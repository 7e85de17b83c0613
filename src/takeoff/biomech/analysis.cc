#include "takeoff/biomech/analysis.h"

#include <chrono>

#include "takeoff/core/error.h"

namespace takeoff {

void JumpAnalysisOptions::Check() const {
  contact.Check();
  metrics.Check();
  phases.Check();
}

JumpAnalysis AnalyzeJumps(const BodySeries& series, const JumpAnalysisOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.Check();
  CheckOption(series.fps > 0.0, "fps", series.fps, "fps > 0");
  JumpAnalysis analysis;
  analysis.num_frames = series.size();
  for (const BodySample& s : series.samples) analysis.num_valid_frames += s.valid ? 1 : 0;
  analysis.contact = DetectFootContact(series, options.contact);
  analysis.jumps = MeasureJumps(series, analysis.contact, options.metrics);
  analysis.phases = LabelPhases(series, analysis.contact, &analysis.jumps, options.phases);
  analysis.success = analysis.num_valid_frames > 0;
  int lost_jumps = 0;
  for (const JumpMetrics& jump : analysis.jumps) lost_jumps += jump.rests_on_lost_frames ? 1 : 0;
  analysis.message =
      analysis.success
          ? std::to_string(analysis.jumps.size()) + " jump(s) in " +
                std::to_string(analysis.num_valid_frames) + " of " +
                std::to_string(analysis.num_frames) + " valid frames" +
                (lost_jumps > 0 ? ", " + std::to_string(lost_jumps) + " resting on lost frames"
                                : std::string())
          : "no valid frame in " + std::to_string(analysis.num_frames) + " frames";
  analysis.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return analysis;
}

}  // namespace takeoff
