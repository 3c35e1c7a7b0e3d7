// The long jump landing in the resistive-force pit (sand.mode RFT, worker/sim/rft.hpp): the same
// body, controls, monitor and objectives as the DEM landing (worker/sim/landing.hpp), with the
// sand's force on each segment from the resistive-force law at each body step's start, held over
// the step. No disks: nothing is laid, settled or stepped, and a landing costs about what a
// flight does.
//
// J1 is the smallest x any body part reached below the surface (a break in RFT's level sand). The
// sand begins at sand.pit_start_m (a body part below the surface short of it, after take-off, is
// a landing short of the pit) and, like the floating window's, has no far end.
//
// Must never: do I/O, or throw on a diverging state (that is a FAILED outcome with a reason).
#pragma once

#include "worker/sim/body_model.hpp"
#include "worker/sim/deadline.hpp"
#include "worker/sim/flight.hpp"
#include "worker/sim/landing.hpp"
#include "worker/sim/outcome.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump::sim {

Outcome simulate_rft_landing(const BodyModel& body, const SandModel& sand, const Controls& controls,
                             LandingTrace* trace, const Deadline* deadline = nullptr);

}  // namespace longjump::sim
