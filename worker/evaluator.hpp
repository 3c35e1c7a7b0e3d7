// A problem's evaluation: an immutable evaluator built once from an effective config and shared
// by all of a worker's evaluation threads (hence `evaluate` is const and reentrant), or run in
// the master's process (master/in_process_evaluator.hpp).
//
// Must never: touch sockets; throw out of evaluate (a bad genome or a diverged simulation is a
// FAILED evaluation with a reason, a final answer the master records).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/config.hpp"
#include "longjump/v1/wire.pb.h"

namespace longjump {

struct EvaluationOutcome {
  bool ok = false;
  // Not an answer: this worker could not finish it (memory ran out), which depends on the
  // machine, not on (config, genome). Sent as UNAVAILABLE, so the master gives the task to
  // another worker instead of recording a FAILED that another slot count would not have given.
  bool unavailable = false;
  std::vector<double> objectives;  // the problem's own units and senses
  std::string error;               // why not ok
  v1::Counters counters;           // wall_s is filled by the caller
};

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  /// A pure function of (config, genome): bit-identical on any worker, at any attempt.
  virtual EvaluationOutcome evaluate(std::string_view packed_genome) const = 0;
};

/// Builds the evaluator of an effective config (for longjump: the whole model, validating every
/// number). Throws ConfigError if the config is invalid or this build cannot evaluate it.
std::unique_ptr<Evaluator> make_evaluator(const RunConfig& effective);

/// Throws what make_evaluator would throw; the master calls it before it starts anything.
void validate_problem(const RunConfig& effective);

/// The wire's Result of one evaluation of task `task_id`, attempt `attempt`, that took `wall_s`:
/// OK with the objectives or FAILED with the reason (cut to the wire's kMaxErrorTextBytes).
v1::Result to_result(const EvaluationOutcome& outcome, std::uint64_t task_id, std::uint32_t attempt,
                     double wall_s);

}  // namespace longjump
