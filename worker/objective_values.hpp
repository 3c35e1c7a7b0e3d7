// The optimiser's view of an evaluation's outcome: its objective values in the order of the
// config's `objectives` (v1::Objective values), or the reason it has none. The worker's evaluator
// and `simulate` both map outcomes here, so that a genome means the same to both.
//
// Must never: pass on a non-finite objective as a value (the master would drop it as unusable
// and count it against every worker that computed it).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "worker/sim/outcome.hpp"

namespace longjump {

/// One objective's value (a v1::Objective): J1, J2 or J3 of the outcome, failed or not.
double objective_value(const sim::Outcome& outcome, int objective);

/// The objective values in the order of `objectives` (v1::Objective values), or, if the outcome
/// failed or never came down, the reason and no values.
struct ObjectiveValues {
  std::string error;
  std::vector<double> values;
  bool ok() const { return error.empty(); }
};
ObjectiveValues objective_values(const sim::Outcome& outcome, std::span<const int> objectives);

}  // namespace longjump
