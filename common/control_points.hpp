// The long jump's controls in time: spline knots per muscle at t = 0, spacing, ...,
// control_duration (the paper: 7 at 0.2 s over 1.2 s). The genome's length
// (common/problem_info) and the simulation's controls (worker/sim/body_model) both count them
// here, so that the two cannot disagree.
//
// Header-only and free of protobuf: the simulation library uses it too.
#pragma once

#include <cmath>
#include <cstddef>

namespace longjump {

inline std::size_t control_point_count(double control_duration_s, double control_spacing_s) {
  return static_cast<std::size_t>(std::llround(control_duration_s / control_spacing_s)) + 1;
}

}  // namespace longjump
