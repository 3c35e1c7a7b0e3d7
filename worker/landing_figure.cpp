#include "worker/landing_figure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace longjump {
namespace {

constexpr double kPxPerM = 200.0;   // 1 px = 5 mm
constexpr double kBottomM = -0.35;  // below the pit's floor (0.30 m)
constexpr double kMarginPx = 30.0;

// Viridis at five stops (Smith & van der Walt's matplotlib colour map): speed 0 to 1.
std::string speed_colour(double u) {
  static constexpr std::array<std::array<double, 3>, 5> kStops = {
      {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  u = std::clamp(u, 0.0, 1.0) * static_cast<double>(kStops.size() - 1);
  const auto k = std::min<std::size_t>(kStops.size() - 2, static_cast<std::size_t>(u));
  const double f = u - static_cast<double>(k);
  char out[8];
  std::snprintf(out, sizeof out, "#%02x%02x%02x",
                static_cast<int>(kStops[k][0] + f * (kStops[k + 1][0] - kStops[k][0])),
                static_cast<int>(kStops[k][1] + f * (kStops[k + 1][1] - kStops[k][1])),
                static_cast<int>(kStops[k][2] + f * (kStops[k + 1][2] - kStops[k][2])));
  return out;
}

// One panel's mapping from metres to pixels: x from x0_m, y from the top.
struct Panel {
  double x0_m = 0, left_px = 0, top_px = 0, top_m = 2;
  double px(double x_m) const { return left_px + (x_m - x0_m) * kPxPerM; }
  double py(double y_m) const { return top_px + (top_m - y_m) * kPxPerM; }
};

class Svg {
 public:
  void add(const char* format, auto... args) {
    char line[512];
    std::snprintf(line, sizeof line, format, args...);
    body_ += line;
  }
  void text(std::string s) { body_ += std::move(s); }
  std::string document(double width_px, double height_px) const {
    char head[256];
    std::snprintf(head, sizeof head,
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                  "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\" font-size=\"12\">\n",
                  width_px, height_px, width_px, height_px);
    return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + std::string(head) + body_ + "</svg>\n";
  }

 private:
  std::string body_;
};

// The body at trace sample r: each segment as its capsule.
void draw_body(Svg& svg, const sim::BodyModel& model, const std::vector<double>& q, const Panel& p,
               const char* colour, double opacity, const char* css_class) {
  svg.add("<g class=\"%s\" stroke=\"%s\" stroke-opacity=\"%.2f\" stroke-linecap=\"round\">\n",
          css_class, colour, opacity);
  for (std::size_t s = 0; s < model.segments.size(); ++s) {
    const sim::Segment& seg = model.segments[s];
    const double angle = seg.rest_direction_rad + q[3 * s + 2];
    const double c = std::cos(angle), sn = std::sin(angle);
    const double back = -seg.com_from_proximal_m, front = seg.length_m - seg.com_from_proximal_m;
    const double x = q[3 * s], y = q[3 * s + 1];
    svg.add(
        "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke-width=\"%.1f\"><title>%s"
        "</title></line>\n",
        p.px(x + back * c), p.py(y + back * sn), p.px(x + front * c), p.py(y + front * sn),
        std::max(1.0, 2 * seg.capsule_radius_m * kPxPerM), seg.name.c_str());
  }
  svg.text("</g>\n");
}

void draw_sand(Svg& svg, const sim::SandSnapshot& sand, const Panel& p, double x1_m,
               const LandingFigureOptions& o, bool by_speed) {
  svg.add("<g class=\"sand\"%s>\n", by_speed ? "" : " fill=\"#d9c9a3\"");
  for (std::size_t i = 0; i < sand.x.size(); ++i) {
    if (sand.x[i] < p.x0_m || sand.x[i] > x1_m || sand.y[i] > p.top_m) continue;
    if (by_speed) {
      const double speed = std::hypot(sand.vx[i], sand.vy[i]);
      svg.add("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"%s\"/>\n", p.px(sand.x[i]),
              p.py(sand.y[i]), sand.radius[i] * kPxPerM,
              speed_colour(speed / o.speed_scale_mps).c_str());
    } else {
      svg.add("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\"/>\n", p.px(sand.x[i]), p.py(sand.y[i]),
              sand.radius[i] * kPxPerM);
    }
  }
  svg.text("</g>\n");
}

std::size_t nearest_sample(const std::vector<double>& times, double t) {
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  if (it == times.end()) return times.size() - 1;
  const auto k = static_cast<std::size_t>(it - times.begin());
  return k > 0 && t - times[k - 1] < *it - t ? k - 1 : k;
}

}  // namespace

std::string landing_svg(const sim::BodyModel& model, const sim::LandingTrace& trace,
                        const sim::Outcome& outcome, const LandingFigureOptions& o) {
  const sim::FlightTrace& body = trace.body;
  Svg svg;
  if (body.time_s.empty()) return svg.document(100, 40);
  const double t_end = body.time_s.back();
  const double t_start =
      outcome.touched ? std::max(0.0, outcome.first_contact_time_s - o.lead_s) : 0.0;
  const double interval =
      std::max(o.sequence_interval_s, (t_end - t_start) / static_cast<double>(o.max_figures - 1));
  std::vector<std::size_t> shown;
  for (double t = t_start; t <= t_end + 1e-9; t += interval)
    shown.push_back(nearest_sample(body.time_s, t));

  // The range: every body point shown, and the mark, with half a metre either side.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, top = 0.5;
  for (const std::size_t r : shown) {
    for (std::size_t s = 0; s < model.segments.size(); ++s) {
      const double reach = model.segments[s].length_m + model.segments[s].capsule_radius_m;
      x0 = std::min(x0, body.q[r][3 * s] - reach);
      x1 = std::max(x1, body.q[r][3 * s] + reach);
      top = std::max(top, body.q[r][3 * s + 1] + reach);
    }
  }
  if (outcome.touched) x0 = std::min(x0, outcome.distance_m);
  x0 -= 0.5;
  x1 += 0.5;
  const double width_px = (x1 - x0) * kPxPerM + 2 * kMarginPx;
  const double panel_h = (top - kBottomM) * kPxPerM;

  // The sequence over the sand at the end.
  const Panel seq{x0, kMarginPx, kMarginPx, top};
  // Without disks (sand.mode RFT or NONE) only the surface's line is drawn.
  const bool sand_drawn = !trace.frames.empty() || !trace.marks.empty();
  svg.add(
      "<text x=\"%.0f\" y=\"%.0f\" font-size=\"14\">Landing: the body every %.0f ms from "
      "%.2f s (light) to %.2f s (dark) %s</text>\n",
      kMarginPx, kMarginPx - 10, interval * 1000, body.time_s[shown.front()], t_end,
      sand_drawn ? "over the sand at the end" : "over the sand's level surface");
  svg.add(
      "<line class=\"surface\" x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
      "stroke=\"#999\"/>\n",
      seq.px(x0), seq.py(0), seq.px(x1), seq.py(0));
  // The pit at the end: the window's sand, and the columns it left behind (their imprint).
  for (const sim::SandSnapshot& mark : trace.marks) draw_sand(svg, mark, seq, x1, o, false);
  if (!trace.frames.empty()) draw_sand(svg, trace.frames.back(), seq, x1, o, false);
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const double age =
        shown.size() > 1 ? static_cast<double>(k) / (static_cast<double>(shown.size()) - 1.0) : 1.0;
    char colour[8];
    const int grey = static_cast<int>(190 * (1 - age));
    std::snprintf(colour, sizeof colour, "#%02x%02x%02x", 40 + grey / 2, grey / 3, grey / 3);
    draw_body(svg, model, body.q[shown[k]], seq, colour, 0.35 + 0.5 * age, "figure");
  }
  if (outcome.touched) {
    svg.add(
        "<line class=\"mark\" x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#c00\" "
        "stroke-dasharray=\"6 4\"/>\n",
        seq.px(outcome.distance_m), seq.py(top - 0.1), seq.px(outcome.distance_m),
        seq.py(kBottomM));
    svg.add("<text x=\"%.1f\" y=\"%.1f\" fill=\"#c00\">mark (J1) %.3f m</text>\n",
            seq.px(outcome.distance_m) + 4, seq.py(top - 0.1) + 12, outcome.distance_m);
    svg.add("<path class=\"first-contact\" d=\"M %.1f %.1f l -6 -10 h 12 z\" fill=\"#06c\"/>\n",
            seq.px(outcome.first_contact_x_m), seq.py(0) - 2);
    svg.add("<text x=\"%.1f\" y=\"%.1f\" fill=\"#06c\">first contact %.3f m at %.3f s</text>\n",
            seq.px(outcome.first_contact_x_m) + 8, seq.py(0) - 16, outcome.first_contact_x_m,
            outcome.first_contact_time_s);
  }

  // The frames: sand coloured by speed.
  std::vector<std::size_t> frames;
  if (outcome.touched && !trace.frames.empty()) {
    for (double t = outcome.first_contact_time_s; t <= t_end + 1e-9 && frames.size() < o.max_frames;
         t += o.frame_interval_s) {
      std::size_t best = 0;
      for (std::size_t f = 1; f < trace.frames.size(); ++f)
        if (std::abs(trace.frames[f].t_s - t) < std::abs(trace.frames[best].t_s - t)) best = f;
      frames.push_back(best);
    }
  }
  double y = 2 * kMarginPx + panel_h;
  for (const std::size_t f : frames) {
    const Panel p{x0, kMarginPx, y + 20, top};
    const sim::SandSnapshot& sand = trace.frames[f];
    svg.add("<g class=\"frame\"><text x=\"%.0f\" y=\"%.0f\">t = %.2f s</text>\n", kMarginPx, y + 14,
            sand.t_s);
    for (const sim::SandSnapshot& mark : trace.marks)
      if (mark.t_s <= sand.t_s) draw_sand(svg, mark, p, x1, o, true);
    draw_sand(svg, sand, p, x1, o, true);
    draw_body(svg, model, body.q[nearest_sample(body.time_s, sand.t_s)], p, "#d00", 0.9, "body");
    svg.text("</g>\n");
    y += panel_h + 20;
  }
  if (!frames.empty()) {
    svg.add(
        "<text x=\"%.0f\" y=\"%.0f\">Sand speed: dark 0 to yellow %.0f m/s or more (viridis)"
        "</text>\n",
        kMarginPx, y + 14, o.speed_scale_mps);
    y += 30;
  }
  return svg.document(width_px, y + kMarginPx);
}

}  // namespace longjump
