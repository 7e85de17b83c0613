#pragma once

// The athlete's progression as one self-contained HTML page: per skill, the
// height, distance and take-off angle of every logged jump against the
// session date (inline SVG), and the table of all jumps.

#include <optional>
#include <string>
#include <vector>

#include "takeoff/report/history.h"

namespace takeoff::report {

// The page for `jumps` (in date order, as HistoryDb::Jumps gives them);
// `title` heads it (the athlete's name, or "all athletes").
std::string HistoryHtml(const std::vector<HistoryJump>& jumps, const std::string& title);

// The plain-text progression table `takeoff history` prints: one line per
// jump, columns date, athlete, skill, height, flight, angle, speed,
// distance, somersault, twist, split, confidence, clip.
std::string HistoryTable(const std::vector<HistoryJump>& jumps);

}  // namespace takeoff::report
