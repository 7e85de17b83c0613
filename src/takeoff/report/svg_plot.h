#pragma once

// Small inline SVG line plots for the HTML pages (report.html, the history
// page): no script, no external file, so a page opens offline in any
// browser. A NaN in a series breaks its line (a lost frame is a gap, not an
// interpolation).

#include <string>
#include <string_view>
#include <vector>

namespace takeoff::report {

// One line of a plot.
struct SvgSeries {
  std::string label;         // legend text
  std::string colour;        // CSS colour
  std::vector<double> x, y;  // same length; NaN y breaks the line
  bool dashed = false;
  bool dots = false;  // also mark every point
};

// A vertical line at x (an event: take-off, landing).
struct SvgMarker {
  double x = 0.0;
  std::string label;
  std::string colour = "#555";
};

// A labelled point (the optimum of a curve).
struct SvgPoint {
  double x = 0.0, y = 0.0;
  std::string label;
  std::string colour = "#d62728";
};

// A shaded span of x (a phase, lost frames).
struct SvgBand {
  double x0 = 0.0, x1 = 0.0;
  std::string colour;  // CSS colour with alpha, e.g. "rgba(220,0,0,0.15)"
};

// A plot: title, axis labels, lines, events and spans.
struct SvgPlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<SvgSeries> series;
  std::vector<SvgMarker> markers;
  std::vector<SvgPoint> points;
  std::vector<SvgBand> bands;
  int width = 640;  // viewBox size; the page scales it to its column
  int height = 260;
};

// The <svg> element of the plot (class "plot").
std::string SvgPlotText(const SvgPlot& plot);

// Text with & < > " ' escaped for HTML and SVG.
std::string HtmlEscape(std::string_view text);

}  // namespace takeoff::report
