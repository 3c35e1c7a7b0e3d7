// The whole evaluation of one control set, and its objectives (docs/design.md §1): the flight
// alone when there is no sand (sand.mode NONE), else the landing in the pit. The worker's
// evaluator and `simulate` both come through here, so that a genome means the same to both.
//
// Must never: do I/O, or throw on a diverging state (that is a failed outcome with a reason).
#pragma once

#include <string_view>

#include "worker/sim/body_model.hpp"
#include "worker/sim/deadline.hpp"
#include "worker/sim/flight.hpp"
#include "worker/sim/landing.hpp"
#include "worker/sim/outcome.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump::sim {

/// Why a flight alone that never came down fails as an evaluation.
inline constexpr std::string_view kNoTouchdownReason =
    "the body never reached the sand surface within simulation.duration_s";

/// `sand` null: the flight alone. `trace`, if given, records the body (and the sand's frames).
/// `deadline`, if given, cuts the evaluation off (FAILED, with its reason) once it has passed.
Outcome simulate_jump(const BodyModel& body, const SandModel* sand, const Controls& controls,
                      LandingTrace* trace, const Deadline* deadline = nullptr);

}  // namespace longjump::sim
