#include "worker/objective_values.hpp"

#include <cmath>

#include "common/config.hpp"
#include "worker/sim/jump.hpp"

namespace longjump {

double objective_value(const sim::Outcome& outcome, int objective) {
  return objective == v1::DISTANCE ? outcome.distance_m
         : objective == v1::EFFORT ? outcome.effort
                                   : outcome.peak_joint_load_N;
}

ObjectiveValues objective_values(const sim::Outcome& outcome, std::span<const int> objectives) {
  ObjectiveValues out;
  if (!outcome.ok) {
    out.error = outcome.error;
    return out;
  }
  if (!outcome.touched) {  // the landing fails on this itself; a flight alone is OK without it
    out.error = sim::kNoTouchdownReason;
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

}  // namespace longjump
