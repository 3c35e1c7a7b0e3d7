#include "master/master_service.hpp"

#include <sodium.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <future>
#include <stdexcept>

#include "common/envelope.hpp"
#include "common/problem_info.hpp"

namespace longjump {
namespace {

using Clock = std::chrono::steady_clock;

// Messages read per poll before housekeeping runs again, so that a flood of them cannot starve
// heartbeats and dispatch.
constexpr std::size_t kMaxMessagesPerPoll = 10000;

// A batch that no worker can take (none connected, or every one quarantined) waits for one, and
// says so: first after this long (local workers register within a second or so), then every
// kNoWorkerWarningEvery while it lasts.
constexpr auto kNoWorkerWarningAfter = std::chrono::seconds(10);
constexpr auto kNoWorkerWarningEvery = std::chrono::seconds(60);

// Task ids carry a random epoch so that a result computed for an earlier master at the same
// endpoint can never be mistaken for one of ours.
std::uint64_t random_task_epoch() {
  return (std::uint64_t{randombytes_random()} & 0xFFFFFFu) << 40;
}

}  // namespace

MasterService::MasterService(const std::string& bind_endpoint, const v1::ServiceConfig& service,
                             const CurveServerSettings* curve)
    : router_(context_, zmq::socket_type::router),
      handler_(service, random_task_epoch()),
      keep_alive_period_(
          std::max(std::chrono::milliseconds(1),
                   std::chrono::duration_cast<std::chrono::milliseconds>(
                       std::chrono::duration<double>(service.heartbeat_interval_s() / 4)))) {
  configure_socket(router_);
  router_.set(zmq::sockopt::router_mandatory, 1);
  if (curve != nullptr) zap_ = std::make_unique<ZapHandler>(context_, router_, *curve);
  router_.bind(bind_endpoint);
  endpoint_ = router_.get(zmq::sockopt::last_endpoint);
}

void MasterService::serve_config(const std::string& hash, const RunConfig& effective) {
  handler_.serve_config(hash, effective);
  served_hash_ = hash;
  expected_objectives_ = problem_info(effective).objective_columns.size();
}

void MasterService::send_outgoing() {
  for (const Outgoing& message : outgoing_) {
    const std::string bytes = encode_envelope(message.envelope);
    try {
      // EAGAIN (no result): the peer's queue is full (a peer that does not read); dropped.
      if (!router_.send(zmq::buffer(message.peer),
                        zmq::send_flags::sndmore | zmq::send_flags::dontwait))
        continue;
      router_.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
    } catch (const zmq::error_t& e) {
      // EHOSTUNREACH: the peer is gone; its heartbeats stop and the scheduler expires it.
      spdlog::debug("could not send to {}: {}", message.peer, e.what());
    }
  }
  outgoing_.clear();
}

void MasterService::housekeeping() {
  handler_.housekeeping(Clock::now(), outgoing_);
  send_outgoing();
}

// The rest of a message whose routing id was just read: its first frame is kept for the handler,
// any further ones are drained and only counted (a longjump message is exactly one frame).
void MasterService::receive_one(const zmq::message_t& identity) {
  std::size_t frames = 0;
  zmq::message_t first;
  if (identity.more() && router_.recv(first, zmq::recv_flags::dontwait)) {
    frames = 1;
    for (bool more = first.more(); more; ++frames) {
      zmq::message_t part;
      if (!router_.recv(part, zmq::recv_flags::dontwait)) break;
      more = part.more();
    }
  }
  handler_.handle(identity.to_string(), frames, first.to_string_view(), Clock::now(), outgoing_);
  send_outgoing();
}

std::size_t MasterService::receive_pending() {
  std::size_t received = 0;
  for (; received < kMaxMessagesPerPoll; ++received) {
    zmq::message_t identity;
    if (!router_.recv(identity, zmq::recv_flags::dontwait)) break;
    receive_one(identity);
  }
  return received;
}

void MasterService::poll_once(std::chrono::milliseconds max_wait) {
  // What arrived while the master was busy first: housekeeping judges silences (expire), and the
  // heartbeats waiting here are not silence. And if anything did arrive, no wait below: it may
  // have been what the caller waits for (the batch's last result), and waiting for more would
  // idle the workers for max_wait (it did: 50 ms in one generation of twenty on a microsecond
  // benchmark, bench/RESULTS.md).
  const bool received = receive_pending() > 0;
  housekeeping();  // dispatch what is queued before waiting for answers
  const auto deadline = handler_.scheduler().next_deadline();
  auto wait = received ? std::chrono::milliseconds(0) : max_wait;
  if (deadline != SteadyTime::max()) {
    const auto until =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    wait = std::clamp(until + std::chrono::milliseconds(1), std::chrono::milliseconds(0), wait);
  }
  std::array<zmq::pollitem_t, 1> items = {zmq::pollitem_t{router_.handle(), 0, ZMQ_POLLIN, 0}};
  try {
    zmq::poll(items.data(), items.size(), wait);
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR) throw;
  }
  receive_pending();
  housekeeping();
}

void MasterService::while_busy(const std::function<void()>& work) {
  std::future<void> done = std::async(std::launch::async, work);
  while (done.wait_for(keep_alive_period_) != std::future_status::ready)
    poll_once(std::chrono::milliseconds(0));
  done.get();
}

BatchOutcome MasterService::evaluate(const std::vector<std::string>& genomes,
                                     const BatchHooks& hooks) {
  if (served_hash_.empty()) throw std::logic_error("MasterService::evaluate before serve_config");
  handler_.begin_batch(served_hash_, genomes, expected_objectives_);
  bool interrupted = false;
  std::size_t reported = 0;
  auto next_no_worker_warning = Clock::now() + kNoWorkerWarningAfter;
  while (handler_.batch_done() < handler_.batch_size()) {
    if (hooks.should_stop && hooks.should_stop()) {
      interrupted = true;
      break;
    }
    if (hooks.tick) hooks.tick();
    poll_once(std::chrono::milliseconds(50));
    const Scheduler& scheduler = handler_.scheduler();
    const auto now = Clock::now();
    if (scheduler.workers_taking_tasks() > 0) {
      next_no_worker_warning = now + kNoWorkerWarningAfter;
    } else if (now >= next_no_worker_warning) {
      spdlog::warn(
          "{} of this generation's {} tasks wait, and no worker can take them: {} connected, {} "
          "quarantined. The master listens on {} (longjump-worker --connect {})",
          handler_.batch_size() - handler_.batch_done(), handler_.batch_size(),
          scheduler.worker_count(), scheduler.quarantined_workers(), endpoint_, endpoint_);
      next_no_worker_warning = now + kNoWorkerWarningEvery;
    }
    if (hooks.on_result && handler_.batch_done() != reported) {
      reported = handler_.batch_done();
      hooks.on_result(reported);
    }
  }
  // Whatever is left (interrupted) is forgotten; late results for it are dropped.
  BatchOutcome outcome = handler_.end_batch();
  outcome.interrupted = interrupted;
  return outcome;
}

void MasterService::shutdown_workers(const std::string& reason) {
  handler_.shutdown_workers(reason, outgoing_);
  send_outgoing();
}

}  // namespace longjump
