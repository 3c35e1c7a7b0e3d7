// The report's charts as inline SVG: lines against a common x (traces, history) and scatter
// plots (the front's projections), with axes, ticks, labels and a legend. What is drawn is what
// is given: no smoothing, no resampling (the caller thins a trace if it wants to).
//
// Must never: read files or know what is plotted (the caller names the axes, with units).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace longjump::report {

/// Text as XML character data or an attribute value (&, <, >, " escaped).
std::string xml_escape(std::string_view text);

/// Round tick values covering [lo, hi], about `target` of them (1, 2 or 5 times a power of ten).
std::vector<double> nice_ticks(double lo, double hi, int target);

struct LineSeries {
  std::string name;    // legend entry; empty for none
  std::string colour;  // CSS colour
  std::vector<double> x, y;
};

struct ScatterPoint {
  double x = 0, y = 0;
  std::string title;     // tooltip
  std::string solution;  // non-empty: a selected solution, drawn larger and clickable
};

struct Chart {
  std::string id;  // the <svg>'s id
  std::string title;
  std::string x_label, y_label;  // with units
  double width_px = 520, height_px = 300;
  std::vector<LineSeries> lines;
  std::vector<ScatterPoint> points;
  std::vector<std::pair<double, std::string>> x_markers;  // dashed verticals, labelled
  std::optional<std::pair<double, double>> y_range;       // fixed, else from the data
};

std::string chart_svg(const Chart& chart);

}  // namespace longjump::report
