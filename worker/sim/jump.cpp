#include "worker/sim/jump.hpp"

#include "worker/sim/rft_landing.hpp"

namespace longjump::sim {

Outcome simulate_jump(const BodyModel& body, const SandModel* sand, const Controls& controls,
                      LandingTrace* trace, const Deadline* deadline) {
  if (sand && sand->mode == SandMode::kRft)
    return simulate_rft_landing(body, *sand, controls, trace, deadline);
  if (sand) return simulate_landing(body, *sand, controls, trace, false, deadline);
  return simulate_flight(body, controls, {true, trace ? &trace->body : nullptr, deadline});
}

}  // namespace longjump::sim
