#include "worker/sim/jump.hpp"

#include <cmath>
#include <string>

#include "common/config.hpp"
#include "worker/sim/rft_landing.hpp"

namespace longjump::sim {

Outcome simulate_jump(const BodyModel& body, const SandModel* sand, const Controls& controls,
                      LandingTrace* trace, const Deadline* deadline) {
  if (sand && sand->mode == v1::RFT)
    return simulate_rft_landing(body, *sand, controls, trace, deadline);
  if (sand) return simulate_landing(body, *sand, controls, trace, false, deadline);
  return simulate_flight(body, controls, {true, trace ? &trace->body : nullptr, deadline});
}

double objective_value(const Outcome& outcome, int objective) {
  return objective == v1::DISTANCE ? outcome.distance_m
         : objective == v1::EFFORT ? outcome.effort
                                   : outcome.peak_joint_load_N;
}

ObjectiveValues objective_values(const Outcome& outcome, std::span<const int> objectives) {
  ObjectiveValues out;
  if (!outcome.ok) {
    out.error = outcome.error;
    return out;
  }
  if (!outcome.touched) {  // the landing fails on this itself; a flight alone is OK without it
    out.error = kNoTouchdownReason;
    return out;
  }
  for (const int o : objectives) {
    const double value = objective_value(outcome, o);
    // A status OK never carries a non-finite objective: the master would drop it as unusable
    // and count it against every worker that computed it.
    if (!std::isfinite(value)) {
      out.values.clear();
      out.error = std::string("the ") +
                  (o == v1::DISTANCE ? "distance"
                   : o == v1::EFFORT ? "effort"
                                     : "peak joint load") +
                  " objective is " + std::to_string(value) + ": the simulation diverged";
      return out;
    }
    out.values.push_back(value);
  }
  return out;
}

}  // namespace longjump::sim
