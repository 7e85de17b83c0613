#pragma once

// The seam between analysis files and the recognizer (recognize/): labelled
// training sequences from truth files, and the skill and phases of a pose
// analysis.

#include <string>
#include <vector>

#include "takeoff/biomech/analysis.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/motion/body_sample.h"
#include "takeoff/recognize/model.h"
#include "takeoff/recognize/recognizer.h"
#include "takeoff/recognize/train.h"

namespace takeoff::pipeline {

// A training sequence from a truth file (or any file with phases and jump
// skills): the poses as BodySeriesFromAnalysisFile() reads them, each
// frame's phase ("other" for frames absent from the file), each jump's
// skill and frames. `name` labels messages. Throws as BodySeriesFromAnalysisFile().
recognize::LabelledSequence LabelledSequenceFromFile(const io::AnalysisFile& file,
                                                     const std::string& name);

// A training sequence from a tracker's poses of a clip whose truth is known:
// the poses are `tracked`'s, the labels the truth's (each frame's phase and
// each jump's skill), so the recognizer learns what the tracker really
// measures. Each truth jump takes the take-off and landing frames of the
// flight biomech finds in the tracked poses that overlaps it most (what the
// recognizer is given at run time), the truth's own when biomech found none.
// A flight biomech finds that overlaps no truth jump (feet lifted by tracking
// noise) is labelled `unknown` when `phantom_flights_unknown`, else left out
// (its frames keep the truth's ground phases). Throws as
// BodySeriesFromAnalysisFile(), and InputError when `truth` has no frame rate.
recognize::LabelledSequence LabelledSequenceFromTrackedFile(const io::AnalysisFile& tracked,
                                                            const io::AnalysisFile& truth,
                                                            const std::string& name,
                                                            bool phantom_flights_unknown = false);

// Recognition of a series whose jumps biomech found: the flights are
// biomech's (take-off and landing frames), the skill and phases the
// recognizer's. `model` null: the shipped model; when there is none either,
// the result has success = false.
recognize::Recognition RecognizeSeries(const BodySeries& series, const JumpAnalysis& jumps,
                                       const recognize::RecognizerModel* model,
                                       const recognize::RecognizerOptions& options = {});

}  // namespace takeoff::pipeline
