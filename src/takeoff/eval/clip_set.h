#pragma once

// Loading the files `takeoff eval` compares: one truth/result pair, or two
// folders of clips matched by subfolder name (D/<clip>/truth.json against
// R/<clip>/analysis.json).

#include <string>

#include "takeoff/eval/evaluate.h"
#include "takeoff/io/analysis_file.h"

namespace takeoff::eval {

// File name of a clip's truth inside its folder.
inline constexpr const char* kTruthFileName = "truth.json";
// File name of a clip's result inside its folder.
inline constexpr const char* kResultFileName = "analysis.json";

// Reads a truth file; throws takeoff::InputError when it is missing or
// malformed, or does not declare "format": "takeoff-truth".
io::AnalysisFile ReadTruthFile(const std::string& path);

// Evaluates one pair of files; both must exist and parse (InputError otherwise).
EvalReport EvaluateFiles(const std::string& truth_path, const std::string& result_path,
                         const EvalOptions& options);

// Evaluates every subfolder <clip> of `truth_dir` holding truth.json, in name
// order, against result_dir/<clip>/analysis.json. A missing result is
// evaluated as an empty analysis (every frame and jump a miss) with
// result_present = false. Throws InputError when a folder is missing, no clip
// is found, or a file present is malformed.
EvalReport EvaluateDirectories(const std::string& truth_dir, const std::string& result_dir,
                               const EvalOptions& options);

}  // namespace takeoff::eval
