// How the run driver has a generation's genomes evaluated: one interface, which the master service
// (workers over the wire, master_service.hpp) and an in-process evaluator
// (in_process_evaluator.hpp) both implement. The driver sees one result per genome in batch order,
// however it was computed.
//
// Must never: decide anything about the optimisation, or write files.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "longjump/v1/wire.pb.h"

namespace longjump {

struct BatchHooks {
  std::function<bool()> should_stop;                // polled; true interrupts the batch
  std::function<void()> tick;                       // called every loop turn (supervision)
  std::function<void(std::size_t done)> on_result;  // after each accepted result
};

struct BatchOutcome {
  std::vector<std::optional<v1::Result>> results;  // by batch index; all set unless interrupted
  std::vector<std::string> workers;  // by batch index: Hello.worker_id of the result's worker
  bool interrupted = false;
};

class BatchEvaluator {
 public:
  virtual ~BatchEvaluator() = default;
  /// Evaluates `genomes` (packed, of the config being run). An interrupted batch (should_stop)
  /// returns the results it has; the rest are unset.
  virtual BatchOutcome evaluate(const std::vector<std::string>& genomes,
                                const BatchHooks& hooks) = 0;
  /// Runs `work`, the driver's own computing between batches (selection, the checkpoint, the
  /// outputs), and rethrows what it throws. An evaluator with peers keeps them served meanwhile:
  /// a long selection or a slow disk must not look like a lost master to its workers.
  virtual void while_busy(const std::function<void()>& work) { work(); }
};

}  // namespace longjump
