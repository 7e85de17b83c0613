#pragma once

// Output of `takeoff eval`: a readable table for the terminal and the report
// as JSON (field names as in evaluate.h; undefined values are null).

#include <string>

#include "takeoff/eval/evaluate.h"

namespace takeoff::eval {

// The report as plain-text tables: one row per clip and a mean row for the
// frame and jump measures, then the mean |error| of every jump metric, then
// one line per truth jump. Undefined values print as "-".
std::string FormatReportTable(const EvalReport& report);

// The report as pretty-printed JSON ({"format": "takeoff-eval", "version": 1,
// "clips": [...], "mean": {...}}).
std::string ReportToJsonText(const EvalReport& report);

// Writes ReportToJsonText(report) to `path` atomically (io/atomic_file.h).
void WriteReportJson(const std::string& path, const EvalReport& report);

}  // namespace takeoff::eval
