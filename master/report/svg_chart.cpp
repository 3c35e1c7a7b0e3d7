#include "master/report/svg_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace longjump::report {
namespace {

constexpr double kLeft = 64, kRight = 16, kTop = 28, kBottom = 44;

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

std::string tick_label(double v, double step) {
  char text[32];
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(text, sizeof text, "%.*f", std::clamp(decimals, 0, 9), v == 0 ? 0.0 : v);
  return text;
}

// [lo, hi] of the finite values, widened when empty or flat.
std::pair<double, double> range_of(const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) return {0.0, 1.0};
  if (lo == hi) {
    const double pad = lo == 0 ? 1.0 : std::abs(lo) * 0.05;
    return {lo - pad, hi + pad};
  }
  const double pad = (hi - lo) * 0.05;
  return {lo - pad, hi + pad};
}

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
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
      default:
        out += c;
    }
  }
  return out;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo) || target < 1) return {lo};
  const double raw = (hi - lo) / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * power;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step)
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return ticks;
}

std::string chart_svg(const Chart& c) {
  std::vector<double> xs, ys;
  for (const auto& l : c.lines) {
    xs.insert(xs.end(), l.x.begin(), l.x.end());
    ys.insert(ys.end(), l.y.begin(), l.y.end());
  }
  for (const auto& p : c.points) {
    xs.push_back(p.x);
    ys.push_back(p.y);
  }
  const auto [x0, x1] = range_of(xs);
  const auto [y0, y1] = c.y_range ? *c.y_range : range_of(ys);
  const double plot_w = c.width_px - kLeft - kRight, plot_h = c.height_px - kTop - kBottom;
  const auto px = [&](double x) { return kLeft + (x - x0) / (x1 - x0) * plot_w; };
  const auto py = [&](double y) { return kTop + (y1 - y) / (y1 - y0) * plot_h; };

  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" id=\"" +
                  xml_escape(c.id) + "\" width=\"" + number(c.width_px) + "\" height=\"" +
                  number(c.height_px) + "\" viewBox=\"0 0 " + number(c.width_px) + " " +
                  number(c.height_px) + "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  s += "<text x=\"" + number(kLeft) + "\" y=\"16\" font-size=\"13\" font-weight=\"bold\">" +
       xml_escape(c.title) + "</text>\n";
  // Axes and ticks.
  s += "<g class=\"axes\" stroke=\"#444\" fill=\"none\"><rect x=\"" + number(kLeft) + "\" y=\"" +
       number(kTop) + "\" width=\"" + number(plot_w) + "\" height=\"" + number(plot_h) +
       "\"/></g>\n<g class=\"ticks\" fill=\"#444\">\n";
  const auto xt = nice_ticks(x0, x1, 6), yt = nice_ticks(y0, y1, 5);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (const double t : xt) {
    s += "<line x1=\"" + number(px(t)) + "\" x2=\"" + number(px(t)) + "\" y1=\"" +
         number(kTop + plot_h) + "\" y2=\"" + number(kTop + plot_h + 4) +
         "\" stroke=\"#444\"/><text x=\"" + number(px(t)) + "\" y=\"" + number(kTop + plot_h + 16) +
         "\" text-anchor=\"middle\">" + tick_label(t, xstep) + "</text>\n";
  }
  for (const double t : yt) {
    s += "<line x1=\"" + number(kLeft - 4) + "\" x2=\"" + number(kLeft + plot_w) + "\" y1=\"" +
         number(py(t)) + "\" y2=\"" + number(py(t)) + "\" stroke=\"#ddd\"/><text x=\"" +
         number(kLeft - 6) + "\" y=\"" + number(py(t) + 4) + "\" text-anchor=\"end\">" +
         tick_label(t, ystep) + "</text>\n";
  }
  s += "</g>\n<text class=\"x-label\" x=\"" + number(kLeft + plot_w / 2) + "\" y=\"" +
       number(c.height_px - 8) + "\" text-anchor=\"middle\">" + xml_escape(c.x_label) +
       "</text>\n<text class=\"y-label\" transform=\"translate(14 " + number(kTop + plot_h / 2) +
       ") rotate(-90)\" text-anchor=\"middle\">" + xml_escape(c.y_label) + "</text>\n";

  for (const auto& [x, label] : c.x_markers) {
    if (!(x >= x0 && x <= x1)) continue;
    s += "<g class=\"marker\"><line x1=\"" + number(px(x)) + "\" x2=\"" + number(px(x)) +
         "\" y1=\"" + number(kTop) + "\" y2=\"" + number(kTop + plot_h) +
         "\" stroke=\"#06c\" stroke-dasharray=\"4 3\"/><text x=\"" + number(px(x) + 3) + "\" y=\"" +
         number(kTop + 10) + "\" fill=\"#06c\">" + xml_escape(label) + "</text></g>\n";
  }
  // Lines, clipped to the plot (a fixed y range may cut them).
  s += "<clipPath id=\"" + xml_escape(c.id) + "-clip\"><rect x=\"" + number(kLeft) + "\" y=\"" +
       number(kTop) + "\" width=\"" + number(plot_w) + "\" height=\"" + number(plot_h) +
       "\"/></clipPath>\n<g clip-path=\"url(#" + xml_escape(c.id) + "-clip)\">\n";
  for (const auto& l : c.lines) {
    s += "<polyline class=\"series\" fill=\"none\" stroke=\"" + xml_escape(l.colour) +
         "\" stroke-width=\"1.5\" points=\"";
    for (std::size_t i = 0; i < l.x.size() && i < l.y.size(); ++i) {
      if (std::isfinite(l.x[i]) && std::isfinite(l.y[i]))
        s += number(px(l.x[i])) + "," + number(py(l.y[i])) + " ";
    }
    s += "\"><title>" + xml_escape(l.name) + "</title></polyline>\n";
  }
  s += "</g>\n";
  // Points: the plain ones first, so that the selected ones are on top.
  for (const bool selected : {false, true}) {
    for (const auto& p : c.points) {
      if (p.solution.empty() == selected || !std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      s += "<circle class=\"" + std::string(selected ? "point selected" : "point") + "\" cx=\"" +
           number(px(p.x)) + "\" cy=\"" + number(py(p.y)) + "\" r=\"" + (selected ? "6" : "3.5") +
           "\"" + (selected ? " data-solution=\"" + xml_escape(p.solution) + "\"" : "") +
           "><title>" + xml_escape(p.title) + "</title></circle>\n";
    }
  }
  // Legend, top right inside the plot.
  double ly = kTop + 14;
  for (const auto& l : c.lines) {
    if (l.name.empty()) continue;
    s += "<g class=\"legend\"><line x1=\"" + number(kLeft + plot_w - 92) + "\" x2=\"" +
         number(kLeft + plot_w - 76) + "\" y1=\"" + number(ly - 4) + "\" y2=\"" + number(ly - 4) +
         "\" stroke=\"" + xml_escape(l.colour) + "\" stroke-width=\"2\"/><text x=\"" +
         number(kLeft + plot_w - 72) + "\" y=\"" + number(ly) + "\">" + xml_escape(l.name) +
         "</text></g>\n";
    ly += 14;
  }
  return s + "</svg>\n";
}

}  // namespace longjump::report
