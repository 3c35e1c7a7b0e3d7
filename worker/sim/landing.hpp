// The whole long-jump evaluation (paper sections II-IV): the body flies from take-off with large
// RK4 steps while no body point is near the sand, and the sand lies still and is not integrated.
// When a body point comes within coupling_margin of the surface over the pit, the pit (FULL) or
// the floating window (FLOATING) is laid there and body and sand step together: each body RK4
// step is split into sand steps, during which the body's capsules move rigidly with the body's
// velocities at the step's start and push on the disks; the disks' reaction, averaged over the
// sand steps and scaled by body width / slab depth, acts on the body during its step.
//
// Objectives (docs/design.md §1): J1 the smallest x of any body-sand contact (the break in the sand
// nearest the take-off line), J2 the effort over the controls' span, J3 the largest axial joint
// force at hip, knee or ankle after the first sand contact. The landing may run on past the last
// control knot (holding its value) and ends once the body rests (StepMonitor::at_rest).
//
// Must never: do I/O, or throw on a diverging state (that is a FAILED outcome with a reason).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "worker/sim/body_model.hpp"
#include "worker/sim/flight.hpp"
#include "worker/sim/outcome.hpp"
#include "worker/sim/sand_model.hpp"
#include "worker/sim/sand_pit.hpp"

namespace longjump::sim {

struct LandingTrace {
  FlightTrace body;
  std::vector<SandSnapshot> frames;  // every frame_interval_s once the sand is laid
  std::vector<SandSnapshot> marks;   // columns recorded as they left the floating window
  double frame_interval_s = 0.02;
};

Outcome simulate_landing(const BodyModel& body, const SandModel& sand, const Controls& controls,
                         LandingTrace* trace, bool profile = false,
                         const Deadline* deadline = nullptr);

/// The end of any landing loop (this one, the resistive-force pit's): a landing that never
/// touched the sand fails saying so, and the monitor's J2, J3 and drift go into the outcome.
void finish_landing(Outcome& out, const StepMonitor& monitor, const BodyState& final_state);

}  // namespace longjump::sim
