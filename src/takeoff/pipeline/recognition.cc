#include "takeoff/pipeline/recognition.h"

#include <algorithm>
#include <cmath>

#include "takeoff/core/error.h"
#include "takeoff/pipeline/pose_analysis.h"
#include "takeoff/recognize/features.h"

namespace takeoff::pipeline {
namespace {

Phase FromFilePhase(io::Phase phase) {
  for (Phase p : {Phase::kStand, Phase::kApproach, Phase::kCrouch, Phase::kTakeoff, Phase::kFlight,
                  Phase::kLanding, Phase::kOther}) {
    if (PhaseName(p) == io::PhaseName(phase)) return p;
  }
  return Phase::kOther;
}

}  // namespace

recognize::LabelledSequence LabelledSequenceFromFile(const io::AnalysisFile& file,
                                                     const std::string& name) {
  recognize::LabelledSequence s;
  s.name = name;
  s.series = BodySeriesFromAnalysisFile(file, file.video.fps);
  s.phases.assign(s.series.size(), Phase::kOther);
  for (const io::FrameRecord& frame : file.frames)
    s.phases[frame.frame] = FromFilePhase(frame.phase);
  for (const io::JumpRecord& jump : file.jumps) {
    recognize::LabelledJump j;
    j.skill = std::string(io::SkillName(jump.skill));
    j.start_frame = static_cast<int>(jump.start_frame);
    j.takeoff_frame = static_cast<int>(jump.takeoff_frame);
    j.landing_frame = static_cast<int>(jump.landing_frame);
    j.end_frame = static_cast<int>(jump.end_frame);
    s.jumps.push_back(j);
  }
  return s;
}

recognize::LabelledSequence LabelledSequenceFromTrackedFile(const io::AnalysisFile& tracked,
                                                            const io::AnalysisFile& truth,
                                                            const std::string& name,
                                                            bool phantom_flights_unknown) {
  const double fps = truth.video.fps;
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw InputError(name + ": the truth has no frame rate (video.fps = " + std::to_string(fps) +
                     ")");
  }
  const recognize::LabelledSequence labels = LabelledSequenceFromFile(truth, name);
  recognize::LabelledSequence s;
  s.name = name + " (tracked)";
  s.tracked = true;
  s.series = BodySeriesFromAnalysisFile(tracked, fps);
  const int n = s.series.size();
  s.phases.assign(n, Phase::kOther);
  for (int f = 0; f < n && f < static_cast<int>(labels.phases.size()); ++f) {
    s.phases[f] = labels.phases[f];
  }
  const JumpAnalysis flights = AnalyzeJumps(s.series, PoseAnalysisOptions{}.jumps);
  std::vector<bool> matched(flights.jumps.size(), false);
  for (recognize::LabelledJump jump : labels.jumps) {
    if (jump.takeoff_frame >= n) continue;
    int best = -1;
    int64_t best_overlap = 0;
    for (size_t k = 0; k < flights.jumps.size(); ++k) {
      const JumpMetrics& m = flights.jumps[k];
      const int64_t overlap = std::min<int64_t>(jump.landing_frame, m.landing_frame) -
                              std::max<int64_t>(jump.takeoff_frame, m.takeoff_frame) + 1;
      if (!matched[k] && overlap > best_overlap) {
        best_overlap = overlap;
        best = static_cast<int>(k);
      }
    }
    if (best >= 0) {
      matched[best] = true;
      jump.takeoff_frame = static_cast<int>(flights.jumps[best].takeoff_frame);
      jump.landing_frame = static_cast<int>(flights.jumps[best].landing_frame);
      jump.start_frame = std::min(jump.start_frame, jump.takeoff_frame);
      jump.end_frame = std::max(jump.end_frame, jump.landing_frame);
    }
    s.jumps.push_back(jump);
  }
  if (phantom_flights_unknown) {
    for (size_t k = 0; k < flights.jumps.size(); ++k) {
      if (matched[k]) continue;
      recognize::LabelledJump jump;
      jump.skill = "unknown";
      jump.takeoff_frame = static_cast<int>(flights.jumps[k].takeoff_frame);
      jump.landing_frame = static_cast<int>(flights.jumps[k].landing_frame);
      jump.start_frame = jump.takeoff_frame;
      jump.end_frame = jump.landing_frame;
      s.jumps.push_back(jump);
    }
    std::sort(s.jumps.begin(), s.jumps.end(),
              [](const recognize::LabelledJump& a, const recognize::LabelledJump& b) {
                return a.takeoff_frame < b.takeoff_frame;
              });
  }
  return s;
}

recognize::Recognition RecognizeSeries(const BodySeries& series, const JumpAnalysis& jumps,
                                       const recognize::RecognizerModel* model,
                                       const recognize::RecognizerOptions& options) {
  if (!model) model = recognize::ShippedModel();
  if (!model) {
    recognize::Recognition none;
    none.message = "no recognizer model";
    return none;
  }
  const recognize::FeatureSeries features = recognize::ComputeFeatures(series, model->features);
  std::vector<recognize::Flight> flights;
  for (const JumpMetrics& jump : jumps.jumps) {
    flights.push_back({static_cast<int>(jump.takeoff_frame), static_cast<int>(jump.landing_frame)});
  }
  return recognize::RecognizeWithFlights(*model, features, flights, options);
}

}  // namespace takeoff::pipeline
