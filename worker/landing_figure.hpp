// The landing as a person looks at it (the paper's Figs. 3-5): an SVG of stick figures over the
// sand, written by `simulate` as DIR/landing.svg and meant for the run's report too.
//
// Two parts, both in metres on the same scale (y up, the board's surface at y = 0):
// - the sequence: the body every `sequence_interval_s` from shortly before its first contact to
//   the end, each segment drawn as its capsule (a line as wide as the capsule with round caps, so
//   what is drawn is what touches the sand), later figures darker, over the sand at the end; the
//   landing mark (J1) and the first contact marked, and the distance written;
// - the frames: one panel every `frame_interval_s` from the first contact, the sand's disks
//   coloured by speed (0 to `speed_scale_mps`) and the body at that instant.
//
// Must never: simulate, or read files: it draws what it is given.
#pragma once

#include <string>

#include "worker/sim/body_model.hpp"
#include "worker/sim/landing.hpp"
#include "worker/sim/outcome.hpp"

namespace longjump {

struct LandingFigureOptions {
  double sequence_interval_s = 0.04;  // the paper's Figs. 4 and 5
  double lead_s = 0.08;               // the sequence starts this long before the first contact
  std::size_t max_figures = 24;       // a longer landing widens the interval
  double frame_interval_s = 0.1;
  std::size_t max_frames = 12;
  double speed_scale_mps = 3.0;  // disks this fast or faster get the last colour
};

/// The SVG document. Empty trace or no contact: the flight alone, without the sand.
std::string landing_svg(const sim::BodyModel& model, const sim::LandingTrace& trace,
                        const sim::Outcome& outcome, const LandingFigureOptions& options = {});

}  // namespace longjump
