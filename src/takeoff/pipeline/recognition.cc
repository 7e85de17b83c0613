#include "takeoff/pipeline/recognition.h"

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
