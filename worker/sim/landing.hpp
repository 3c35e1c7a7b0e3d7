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
#include "worker/sim/sand_model.hpp"
#include "worker/sim/sand_pit.hpp"

namespace longjump::sim {

struct LandingTrace {
  FlightTrace body;
  std::vector<SandSnapshot> frames;  // every frame_interval_s once the sand is laid
  std::vector<SandSnapshot> marks;   // columns recorded as they left the floating window
  double frame_interval_s = 0.02;
};

struct LandingOutcome {
  bool ok = false;
  std::string error;
  bool touched_sand = false;
  double first_contact_time_s = 0;
  double first_contact_x_m = 0;
  double distance_m = 0;         // J1
  double effort = 0;             // J2
  double peak_joint_load_N = 0;  // J3
  double coupled_from_s = 0;     // when the sand was laid
  std::uint64_t steps = 0;       // body RK4 steps
  std::uint64_t sand_steps = 0;
  std::uint64_t particle_steps = 0;
  std::uint64_t contacts = 0;  // disk-disk, disk-wall and disk-body contact evaluations
  std::size_t particles = 0;
  std::size_t columns_moved = 0;
  double max_joint_separation_m = 0;
  // Wall-time breakdown, filled when `profile` is set (never part of the results).
  double body_s = 0;
  dem::DemTimings sand;
};

LandingOutcome simulate_landing(const BodyModel& body, const SandModel& sand,
                                const Controls& controls, LandingTrace* trace,
                                bool profile = false);

}  // namespace longjump::sim
