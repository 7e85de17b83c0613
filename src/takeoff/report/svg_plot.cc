#include "takeoff/report/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace takeoff::report {
namespace {

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

std::string Tick(double v, double step) {
  char buffer[32];
  const int decimals = step >= 1.0 ? 0 : step >= 0.1 ? 1 : step >= 0.01 ? 2 : 3;
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buffer;
}

// A "nice" tick step (1, 2 or 5 times a power of ten) for about `ticks` ticks.
double NiceStep(double span, int ticks) {
  const double raw = span / ticks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * power) return m * power;
  }
  return 10.0 * power;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void Finish() {
    if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
    if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;
  }
};

}  // namespace

std::string HtmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

std::string SvgPlotText(const SvgPlot& plot) {
  Range xr, yr;
  for (const SvgSeries& s : plot.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (std::isfinite(s.y[i])) {
        xr.Add(s.x[i]);
        yr.Add(s.y[i]);
      }
    }
  }
  for (const SvgPoint& p : plot.points) xr.Add(p.x), yr.Add(p.y);
  xr.Finish();
  yr.Finish();
  const double ystep = NiceStep(yr.hi - yr.lo, 5);
  yr.lo = std::floor(yr.lo / ystep) * ystep;
  yr.hi = std::ceil(yr.hi / ystep) * ystep;
  const double xstep = NiceStep(xr.hi - xr.lo, 8);

  // The legend goes beside the title when both fit, else on a row of its own.
  double legend_width = 0.0;
  for (const SvgSeries& s : plot.series)
    legend_width += 7.0 * static_cast<double>(s.label.size()) + 26;
  const double title_width = 8.5 * static_cast<double>(plot.title.size()) + 58;
  const bool legend_row = title_width + legend_width > plot.width - 14;
  const double left = 58, right = 14, top = legend_row ? 48 : 30, bottom = 44;
  const double legend_y = legend_row ? 36 : 18;
  const double w = plot.width - left - right, h = plot.height - top - bottom;
  const auto X = [&](double x) { return left + (x - xr.lo) / (xr.hi - xr.lo) * w; };
  const auto Y = [&](double y) { return top + (1.0 - (y - yr.lo) / (yr.hi - yr.lo)) * h; };

  std::string svg = "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " +
                    std::to_string(plot.width) + " " + std::to_string(plot.height) +
                    "\" role=\"img\" aria-label=\"" + HtmlEscape(plot.title) + "\">\n";
  svg += "<text x=\"" + Num(left) + "\" y=\"18\" class=\"plot-title\">" + HtmlEscape(plot.title) +
         "</text>\n";
  for (const SvgBand& b : plot.bands) {
    const double x0 = X(std::clamp(b.x0, xr.lo, xr.hi)), x1 = X(std::clamp(b.x1, xr.lo, xr.hi));
    svg += "<rect x=\"" + Num(x0) + "\" y=\"" + Num(top) + "\" width=\"" +
           Num(std::max(1.0, x1 - x0)) + "\" height=\"" + Num(h) + "\" fill=\"" + b.colour +
           "\"/>\n";
  }
  // Grid and ticks.
  for (double y = yr.lo; y <= yr.hi + ystep * 1e-6; y += ystep) {
    svg += "<line x1=\"" + Num(left) + "\" x2=\"" + Num(left + w) + "\" y1=\"" + Num(Y(y)) +
           "\" y2=\"" + Num(Y(y)) + "\" stroke=\"#ddd\"/>\n";
    svg += "<text x=\"" + Num(left - 6) + "\" y=\"" + Num(Y(y) + 4) +
           "\" text-anchor=\"end\" class=\"tick\">" + Tick(y, ystep) + "</text>\n";
  }
  for (double x = std::ceil(xr.lo / xstep) * xstep; x <= xr.hi + xstep * 1e-6; x += xstep) {
    svg += "<line x1=\"" + Num(X(x)) + "\" x2=\"" + Num(X(x)) + "\" y1=\"" + Num(top + h) +
           "\" y2=\"" + Num(top + h + 4) + "\" stroke=\"#888\"/>\n";
    svg += "<text x=\"" + Num(X(x)) + "\" y=\"" + Num(top + h + 16) +
           "\" text-anchor=\"middle\" class=\"tick\">" + Tick(x, xstep) + "</text>\n";
  }
  svg += "<rect x=\"" + Num(left) + "\" y=\"" + Num(top) + "\" width=\"" + Num(w) + "\" height=\"" +
         Num(h) + "\" fill=\"none\" stroke=\"#888\"/>\n";
  svg += "<text x=\"" + Num(left + w / 2) + "\" y=\"" + Num(plot.height - 6) +
         "\" text-anchor=\"middle\" class=\"axis-label\">" + HtmlEscape(plot.x_label) + "</text>\n";
  svg += "<text transform=\"translate(14 " + Num(top + h / 2) +
         ") rotate(-90)\" text-anchor=\"middle\" class=\"axis-label\">" + HtmlEscape(plot.y_label) +
         "</text>\n";
  for (const SvgMarker& m : plot.markers) {
    if (m.x < xr.lo || m.x > xr.hi) continue;
    svg += "<line x1=\"" + Num(X(m.x)) + "\" x2=\"" + Num(X(m.x)) + "\" y1=\"" + Num(top) +
           "\" y2=\"" + Num(top + h) + "\" stroke=\"" + m.colour +
           "\" stroke-dasharray=\"4 3\"/>\n";
    svg += "<text x=\"" + Num(X(m.x) + 3) + "\" y=\"" + Num(top + 11) +
           "\" class=\"marker\" fill=\"" + m.colour + "\">" + HtmlEscape(m.label) + "</text>\n";
  }
  // Lines, split at NaN.
  for (const SvgSeries& s : plot.series) {
    std::string path;
    bool pen_down = false;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i]) || !std::isfinite(s.x[i])) {
        pen_down = false;
        continue;
      }
      // Appended piecewise: `"L" + std::string` trips GCC 12's false -Wrestrict (bug 105329).
      path += pen_down ? 'L' : 'M';
      path += Num(X(s.x[i]));
      path += ' ';
      path += Num(Y(s.y[i]));
      pen_down = true;
    }
    svg += "<path d=\"" + path + "\" fill=\"none\" stroke=\"" + s.colour + "\" stroke-width=\"2\"" +
           (s.dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>\n";
    if (s.dots) {
      for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!std::isfinite(s.y[i])) continue;
        svg += "<circle cx=\"" + Num(X(s.x[i])) + "\" cy=\"" + Num(Y(s.y[i])) +
               "\" r=\"3\" fill=\"" + s.colour + "\"/>\n";
      }
    }
  }
  for (const SvgPoint& p : plot.points) {
    svg += "<circle cx=\"" + Num(X(p.x)) + "\" cy=\"" + Num(Y(p.y)) + "\" r=\"5\" fill=\"" +
           p.colour + "\" stroke=\"#fff\"/>\n";
    svg += "<text x=\"" + Num(X(p.x) + 8) + "\" y=\"" + Num(Y(p.y) - 6) +
           "\" class=\"marker\" fill=\"" + p.colour + "\">" + HtmlEscape(p.label) + "</text>\n";
  }
  // Legend: right-aligned beside the title, or from the left on its own row.
  double lx = legend_row ? left : left + w - legend_width;
  for (const SvgSeries& s : plot.series) {
    const double width = 7.0 * static_cast<double>(s.label.size()) + 26;
    svg += "<line x1=\"" + Num(lx) + "\" x2=\"" + Num(lx + 16) + "\" y1=\"" + Num(legend_y - 4) +
           "\" y2=\"" + Num(legend_y - 4) + "\" stroke=\"" + s.colour + "\" stroke-width=\"3\"" +
           (s.dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>\n";
    svg += "<text x=\"" + Num(lx + 20) + "\" y=\"" + Num(legend_y) + "\" class=\"legend\">" +
           HtmlEscape(s.label) + "</text>\n";
    lx += width;
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace takeoff::report
