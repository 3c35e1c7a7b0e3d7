#include "master/message_handler.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "common/genome.hpp"
#include "common/utf8_text.hpp"
#include "common/wire_limits.hpp"

namespace longjump {
namespace {

SchedulerSettings scheduler_settings(const v1::ServiceConfig& s) {
  SchedulerSettings settings;
  settings.heartbeat_interval = std::chrono::duration<double>(s.heartbeat_interval_s());
  settings.liveness = s.heartbeat_liveness();
  settings.task_lease = std::chrono::duration<double>(s.task_lease_s());
  settings.tasks_per_slot = s.tasks_per_slot();
  settings.quarantine_after = s.quarantine_after();
  settings.backup_after = s.backup_after();
  return settings;
}

// Log the first few unusable results in full, then only every thousandth: a hostile worker must
// not become a flood of log lines.
bool worth_logging(std::uint64_t count) {
  return count <= 10 || count % 1000 == 0;
}

}  // namespace

DropReason drop_reason_of(DecodeFailure failure) {
  switch (failure) {
    case DecodeFailure::kOversized:
      return DropReason::kOversized;
    case DecodeFailure::kWrongVersion:
      return DropReason::kWrongVersion;
    case DecodeFailure::kNoBody:
      return DropReason::kNoBody;
    case DecodeFailure::kUnknownBody:
      return DropReason::kUnknownBody;
    case DecodeFailure::kNone:
    case DecodeFailure::kNotProtobuf:
      break;
  }
  return DropReason::kNotProtobuf;
}

MessageHandler::MessageHandler(const v1::ServiceConfig& service, std::uint64_t task_epoch)
    : service_(service), scheduler_(scheduler_settings(service)), task_epoch_(task_epoch) {}

void MessageHandler::serve_config(const std::string& hash, const RunConfig& effective) {
  configs_[hash] = effective;
}

void MessageHandler::begin_batch(const std::string& hash, std::vector<std::string> genomes,
                                 std::size_t expected_objectives) {
  scheduler_.cancel_all();
  latency_.forget_all();
  hash_ = hash;
  expected_objectives_ = expected_objectives;
  genomes_ = std::move(genomes);
  results_.assign(genomes_.size(), std::nullopt);
  workers_.assign(genomes_.size(), std::string());
  done_ = 0;
  index_.clear();
  for (std::size_t i = 0; i < genomes_.size(); ++i) {
    const std::uint64_t id = task_epoch_ | next_task_++;
    index_[id] = i;
    scheduler_.add_task(id);
  }
}

BatchOutcome MessageHandler::end_batch() {
  scheduler_.cancel_all();
  latency_.forget_all();
  BatchOutcome outcome;
  outcome.results = std::move(results_);
  outcome.workers = std::move(workers_);
  results_.clear();
  workers_.clear();
  genomes_.clear();
  index_.clear();
  done_ = 0;
  return outcome;
}

void MessageHandler::reject(const PeerId& peer, const std::string& reason,
                            v1::ProtocolVersion supported, std::vector<Outgoing>& out) {
  ++stats_.rejected_workers;
  Outgoing reply{peer, {}};
  reply.envelope.mutable_reject()->set_reason(reason);
  reply.envelope.mutable_reject()->set_supported_version(supported);
  out.push_back(std::move(reply));
}

void MessageHandler::handle(const PeerId& peer, std::size_t frames, std::string_view first_frame,
                            SteadyTime now, std::vector<Outgoing>& out) {
  if (frames != 1) {
    drops_.drop(DropReason::kFrameCount, peer,
                "message of " + std::to_string(frames) + " frames (expected 1)");
    return;
  }
  const DecodedEnvelope decoded = decode_envelope(first_frame);
  if (!decoded.envelope) {
    if (decoded.failure == DecodeFailure::kWrongVersion) {
      reject(peer, decoded.error, v1::PROTOCOL_VERSION_CURRENT, out);
    }
    drops_.drop(drop_reason_of(decoded.failure), peer, decoded.error);
    return;
  }
  handle_envelope(peer, *decoded.envelope, now, out);
}

void MessageHandler::handle_hello(const PeerId& peer, const v1::Hello& hello, SteadyTime now,
                                  std::vector<Outgoing>& out) {
  std::string why;
  if (hello.slots() == 0 || hello.slots() > kMaxWorkerSlots) {
    why = "Hello.slots = " + std::to_string(hello.slots()) + " is not allowed (allowed: 1 to " +
          std::to_string(kMaxWorkerSlots) + ")";
  } else if (hello.worker_id().size() > kMaxWorkerIdBytes) {
    why = "Hello.worker_id of " + std::to_string(hello.worker_id().size()) +
          " bytes is not allowed (allowed: at most " + std::to_string(kMaxWorkerIdBytes) + ")";
  } else if (const std::size_t at = first_control_character(hello.worker_id());
             at != std::string::npos) {
    // The id names the worker in every log line, service.json and failures.csv: a newline in
    // it would let the worker write log lines of its own.
    why = "Hello.worker_id \"" + printable_text(hello.worker_id()) +
          "\" is not allowed: a control character at byte " + std::to_string(at) +
          " (allowed: printable text)";
  }
  if (!why.empty()) {
    reject(peer, why, v1::PROTOCOL_VERSION_UNSPECIFIED, out);
    drops_.drop(DropReason::kBadHello, peer, why);
    return;
  }
  const bool known = scheduler_.is_registered(peer);
  scheduler_.worker_joined(peer, hello.worker_id(), hello.slots(), now);
  if (!known && worth_a_line(peer, "joined", now)) {
    spdlog::info("worker {} joined with {} slots ({} workers)", hello.worker_id(), hello.slots(),
                 scheduler_.worker_count());
  }
  Outgoing welcome{peer, {}};
  welcome.envelope.mutable_welcome()->set_heartbeat_interval_s(service_.heartbeat_interval_s());
  welcome.envelope.mutable_welcome()->set_heartbeat_liveness(service_.heartbeat_liveness());
  out.push_back(std::move(welcome));
}

void MessageHandler::handle_envelope(const PeerId& peer, const v1::Envelope& envelope,
                                     SteadyTime now, std::vector<Outgoing>& out) {
  if (envelope.body_case() == v1::Envelope::kHello) {
    handle_hello(peer, envelope.hello(), now, out);
    return;
  }
  if (!scheduler_.heard_from(peer, now)) {
    drops_.drop(DropReason::kNotRegistered, peer, "message from a peer that has not said Hello");
    return;
  }
  switch (envelope.body_case()) {
    case v1::Envelope::kHeartbeat:
      if (envelope.heartbeat().stopping()) {
        const std::string id = scheduler_.worker_id(peer);
        const Scheduler::Stopping said =
            scheduler_.worker_stopping(peer, envelope.heartbeat().still_running());
        if (said.first && worth_a_line(peer, "stopping", now)) {
          spdlog::info(
              "worker {} is stopping: its {} tasks go to other workers; the results of those it "
              "still runs count",
              id, said.tasks);
        }
        if (said.forgotten && worth_a_line(peer, "stopped", now))
          spdlog::info("worker {} has stopped", id);
      }
      return;
    case v1::Envelope::kConfigRequest: {
      const auto it = configs_.find(envelope.config_request().config_hash());
      if (it == configs_.end()) {
        drops_.drop(DropReason::kUnknownConfig, peer,
                    "ConfigRequest for unknown hash " +
                        envelope.config_request().config_hash().substr(0, 80));
        return;
      }
      const auto [replied, first] = config_replied_.try_emplace({peer, it->first}, now);
      if (!first) {
        if (now - replied->second < kConfigReplyInterval) {
          drops_.drop(DropReason::kRepeatedConfigRequest, peer,
                      "ConfigRequest for " + it->first.substr(0, 16) + " again, within " +
                          std::to_string(kConfigReplyInterval.count()) + " s of its reply");
          return;
        }
        replied->second = now;
      }
      Outgoing reply{peer, {}};
      reply.envelope.mutable_config_reply()->set_config_hash(it->first);
      *reply.envelope.mutable_config_reply()->mutable_config() = it->second;
      out.push_back(std::move(reply));
      return;
    }
    case v1::Envelope::kResult:
      handle_result(peer, envelope.result(), now);
      return;
    default:
      drops_.drop(DropReason::kOutOfProtocol, peer,
                  "out-of-protocol message (body " + std::to_string(envelope.body_case()) +
                      ") from a worker");
  }
}

void MessageHandler::handle_result(const PeerId& peer, const v1::Result& result, SteadyTime now) {
  const auto index = index_.find(result.task_id());
  if (index == index_.end()) {
    scheduler_.complete(peer, result.task_id(), result.attempt(), now);  // frees the slot
    return;  // a late duplicate of an earlier batch, or of a task already answered
  }
  if (scheduler_.quarantined(peer)) {  // not trusted, whatever it says: counted late
    scheduler_.complete(peer, result.task_id(), result.attempt(), now);
    return;
  }
  if (const std::string why = unusable(result); !why.empty()) {
    reject_result(peer, result, why, now);
    return;
  }
  const Completion done = scheduler_.complete(peer, result.task_id(), result.attempt(), now);
  if (done == Completion::kNotGiven) {
    reject_result(peer, result, "a task or attempt this worker was not given", now);
    return;
  }
  if (done != Completion::kCompleted) return;
  results_[index->second] = result;
  workers_[index->second] = scheduler_.worker_id(peer);
  ++done_;
  ++stats_.results;
  if (result.status() == v1::FAILED) ++stats_.failed_results;
  latency_.completed(result.task_id(), result.attempt(), now);
}

// Why the master cannot use a result of the current batch, or empty. A FAILED result's
// objectives are not read.
std::string MessageHandler::unusable(const v1::Result& result) const {
  // A worker of this build cuts its error text (wire_limits.hpp); a longer one would be kept in
  // the run's failures, every checkpoint and the log.
  if (result.error().size() > kMaxErrorTextBytes) {
    return "an error text of " + std::to_string(result.error().size()) + " bytes (at most " +
           std::to_string(kMaxErrorTextBytes) + ")";
  }
  if (result.status() == v1::UNAVAILABLE)
    return "the worker cannot evaluate it: " + printable_text(utf8_prefix(result.error(), 500));
  if (result.status() != v1::OK && result.status() != v1::FAILED)
    return "status " + std::to_string(result.status());
  if (result.status() != v1::OK) return {};
  if (static_cast<std::size_t>(result.objectives_size()) != expected_objectives_) {
    return std::to_string(result.objectives_size()) + " objectives, expected " +
           std::to_string(expected_objectives_);
  }
  for (int i = 0; i < result.objectives_size(); ++i) {
    if (!std::isfinite(result.objectives(i)))
      return "objective " + std::to_string(i) + " is " + std::to_string(result.objectives(i));
  }
  return {};
}

// Dropped and counted; its task goes to another worker at once (Scheduler::reject), so the batch
// gets the result a healthy worker computes, and the archive is the undisturbed run's.
void MessageHandler::reject_result(const PeerId& peer, const v1::Result& result,
                                   const std::string& why, SteadyTime now) {
  const bool quarantined = scheduler_.reject(peer, result.task_id());
  if (worth_logging(scheduler_.counters().rejected_results)) {
    spdlog::warn(
        "unusable Result #{} from worker {} (task {:#x}, attempt {}): {}; dropped, the "
        "task re-dispatched",
        scheduler_.counters().rejected_results, scheduler_.worker_id(peer), result.task_id(),
        result.attempt(), why);
  }
  if (quarantined && worth_a_line(peer, "quarantined", now)) {
    spdlog::warn("worker {} quarantined after {} unusable results: it gets no more tasks",
                 scheduler_.worker_id(peer), service_.quarantine_after());
  }
}

bool MessageHandler::worth_a_line(const PeerId& peer, std::string_view event, SteadyTime now) {
  return worker_events_.admit(std::string(event) + " " + peer, now);
}

void MessageHandler::housekeeping(SteadyTime now, std::vector<Outgoing>& out) {
  if (const auto summary = worker_events_.take_summary(now)) {
    spdlog::info(
        "{} more events of workers (joined, stopping, stopped, dead, quarantined) on {} "
        "connections within {} s, not logged one by one",
        summary->events, summary->peers, summary->window.count());
  }
  const std::uint64_t expired_before = scheduler_.counters().leases_expired;
  for (const auto& dead : scheduler_.expire(now)) {
    if (!worth_a_line(dead, "dead", now)) continue;
    spdlog::warn("worker {} silent for {} heartbeats: declared dead, its tasks re-dispatched",
                 to_hex(dead).substr(0, 32), service_.heartbeat_liveness());
  }
  // A worker whose heartbeats go on while an evaluation never returns loses its tasks only here.
  if (const auto expired = scheduler_.counters().leases_expired - expired_before; expired > 0) {
    spdlog::warn("{} task leases expired after {} s (service.task_lease_s): re-dispatched", expired,
                 service_.task_lease_s());
  }
  for (const auto& peer : scheduler_.heartbeats_due(now)) {
    Outgoing heartbeat{peer, {}};
    heartbeat.envelope.mutable_heartbeat();
    out.push_back(std::move(heartbeat));
  }
  for (const auto& d : scheduler_.dispatch(now)) {
    const auto index = index_.find(d.task_id);
    if (index == index_.end()) continue;  // cannot be: the scheduler holds this batch's only
    Outgoing task{d.peer, {}};
    auto* t = task.envelope.mutable_task();
    t->set_task_id(d.task_id);
    t->set_attempt(d.attempt);
    t->set_config_hash(hash_);
    t->set_genome(genomes_[index->second]);
    out.push_back(std::move(task));
    latency_.dispatched(d.task_id, d.attempt, now);
    if (d.backup) {
      spdlog::debug("task {:#x} straggling: backup attempt {} sent to worker {}", d.task_id,
                    d.attempt, scheduler_.worker_id(d.peer));
    }
  }
  std::erase_if(config_replied_,
                [&](const auto& entry) { return now - entry.second >= kConfigReplyInterval; });
  drops_.summarise(now);
}

void MessageHandler::shutdown_workers(const std::string& reason, std::vector<Outgoing>& out) const {
  for (const auto& peer : scheduler_.peers()) {
    Outgoing shutdown{peer, {}};
    shutdown.envelope.mutable_shutdown()->set_reason(reason);
    out.push_back(std::move(shutdown));
  }
}

}  // namespace longjump
