// The master's side of the wire protocol without its socket: one incoming message (the peer it
// came from, its frames, the time) updates the state (the Scheduler's workers and leases, the
// batch in flight, the counters, the evaluation latency) and yields the messages to send back
// (docs/design.md §5).
//
// MasterService feeds it what its ROUTER receives and sends what it returns; the unit tests and
// tests/fuzz/master_message_input.cpp feed it bytes directly. Anything it cannot use is counted
// under its reason (DropLog) and dropped; a message of another protocol version, or a Hello it
// refuses, is answered with a Reject. A Result is taken only from a worker that said Hello, for a
// task of the batch and an attempt that worker was given, with the batch's number of objectives,
// all finite; an unusable one is dropped and its task given to another worker at once.
//
// Must never: touch a socket, read the clock (the caller passes the time), or write files.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/config.hpp"
#include "common/envelope.hpp"
#include "longjump/v1/wire.pb.h"
#include "master/batch_evaluator.hpp"
#include "master/drop_log.hpp"
#include "master/metrics/latency_tracker.hpp"
#include "master/peer_log_budget.hpp"
#include "master/scheduler.hpp"

namespace longjump {

/// The drop reason of a frame decode_envelope refuses (`failure` is not kNone).
DropReason drop_reason_of(DecodeFailure failure);

struct Outgoing {
  PeerId peer;
  v1::Envelope envelope;
};

struct MasterServiceStats {
  std::uint64_t rejected_workers = 0;  // Rejects sent: another protocol version, a bad Hello
  std::uint64_t results = 0;           // results accepted
  std::uint64_t failed_results = 0;    // of those, status FAILED
};

class MessageHandler {
 public:
  /// Every task id is `task_epoch | n` for n = 0, 1, ... (MasterService draws the epoch at
  /// random, so that a result computed for an earlier master at the same endpoint is never taken
  /// for one of ours).
  MessageHandler(const v1::ServiceConfig& service, std::uint64_t task_epoch);

  /// Makes a config available to workers by its hash.
  void serve_config(const std::string& hash, const RunConfig& effective);

  /// Queues one task per genome (packed) under the config `hash`. Replaces any earlier batch.
  void begin_batch(const std::string& hash, std::vector<std::string> genomes,
                   std::size_t expected_objectives);
  /// The results so far; the tasks left are forgotten (late results for them are dropped).
  BatchOutcome end_batch();
  std::size_t batch_size() const { return results_.size(); }
  std::size_t batch_done() const { return done_; }

  /// Handles one message from `peer`: `frames` frames after the routing id, the first of which
  /// is `first_frame` (a longjump message is exactly one). Appends what to send to `out`.
  void handle(const PeerId& peer, std::size_t frames, std::string_view first_frame, SteadyTime now,
              std::vector<Outgoing>& out);
  /// Declares silent workers dead (their tasks re-dispatched), sends the heartbeats due,
  /// dispatches queued tasks, and logs the summary of drops when one is due.
  void housekeeping(SteadyTime now, std::vector<Outgoing>& out);
  /// A Shutdown for every registered worker.
  void shutdown_workers(const std::string& reason, std::vector<Outgoing>& out) const;

  const Scheduler& scheduler() const { return scheduler_; }
  const MasterServiceStats& stats() const { return stats_; }
  const DropLog& drops() const { return drops_; }
  /// Dispatch to accepted result, per result accepted (its count is stats().results).
  const Histogram& evaluation_latency_s() const { return latency_.latency_s(); }

 private:
  void handle_envelope(const PeerId& peer, const v1::Envelope& envelope, SteadyTime now,
                       std::vector<Outgoing>& out);
  void handle_hello(const PeerId& peer, const v1::Hello& hello, SteadyTime now,
                    std::vector<Outgoing>& out);
  void handle_result(const PeerId& peer, const v1::Result& result, SteadyTime now);
  void reject(const PeerId& peer, const std::string& reason, v1::ProtocolVersion supported,
              std::vector<Outgoing>& out);
  std::string unusable(const v1::Result& result) const;
  void reject_result(const PeerId& peer, const v1::Result& result, const std::string& why,
                     SteadyTime now);
  // Whether to log a worker's coming or going (`event`: "joined", "stopping", ...) in full.
  bool worth_a_line(const PeerId& peer, std::string_view event, SteadyTime now);

  v1::ServiceConfig service_;
  Scheduler scheduler_;
  std::map<std::string, RunConfig> configs_;
  // When each (peer, config hash) was last sent its config: a worker asks once per connection,
  // so a repeat within kConfigReplyInterval is dropped, and a peer that floods ConfigRequests
  // without reading costs the master one small message per interval, not one config per
  // request. Entries older than the interval are forgotten in housekeeping.
  static constexpr std::chrono::seconds kConfigReplyInterval{5};
  std::map<std::pair<PeerId, std::string>, SteadyTime> config_replied_;
  MasterServiceStats stats_;
  DropLog drops_;
  // The workers' comings and goings, each logged once a window up to 200 a minute: a peer saying
  // Hello and stopping again and again, or reconnecting without end, costs a summary line.
  PeerLogBudget worker_events_{std::chrono::seconds(60), 200};
  LatencyTracker latency_;

  // The batch in flight: task id -> batch index, and the genomes to (re)send.
  std::uint64_t task_epoch_ = 0;
  std::uint64_t next_task_ = 0;
  std::string hash_;
  std::size_t expected_objectives_ = 0;
  std::map<std::uint64_t, std::size_t> index_;
  std::vector<std::string> genomes_;
  std::vector<std::optional<v1::Result>> results_;
  std::vector<std::string> workers_;
  std::size_t done_ = 0;
};

}  // namespace longjump
