#include "worker/worker_service.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <system_error>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "common/config.hpp"
#include "common/envelope.hpp"
#include "common/socket_events.hpp"
#include "common/utf8_text.hpp"
#include "common/wire_limits.hpp"
#include "worker/evaluation_pool.hpp"

namespace longjump {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

constexpr const char* kResultsEndpoint = "inproc://longjump-worker-results";
constexpr const char* kBuildVersion = "longjump 0.1.0";

enum class SessionEnd { kMasterLost, kRefused, kStopped, kShutdown, kRejected };

// Why the worker cannot keep the heartbeats a Welcome asks for, or empty (wire_limits.hpp).
std::string unusable_welcome(const v1::Welcome& welcome) {
  const double interval = welcome.heartbeat_interval_s();
  if (!(interval >= kMinHeartbeatInterval_s && interval <= kMaxHeartbeatInterval_s)) {
    return fmt::format("heartbeat_interval_s = {} (allowed: {} to {})", interval,
                       kMinHeartbeatInterval_s, kMaxHeartbeatInterval_s);
  }
  const unsigned liveness = welcome.heartbeat_liveness();
  if (liveness < 1 || liveness > kMaxHeartbeatLiveness) {
    return fmt::format("heartbeat_liveness = {} (allowed: 1 to {})", liveness,
                       kMaxHeartbeatLiveness);
  }
  return {};
}

constexpr int kHandshakeEvents = ZMQ_EVENT_HANDSHAKE_FAILED_AUTH |
                                 ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL |
                                 ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL;

// Why the master refused this worker's handshake, or "" for an event that says nothing of it.
std::string handshake_refusal(const SocketEvent& event, bool curve) {
  switch (event.event) {
    case ZMQ_EVENT_HANDSHAKE_FAILED_AUTH:
      return "the master does not allow this worker's CURVE key (ZAP status " +
             std::to_string(event.value) +
             "): add its public.key to the master's --curve-authorized DIR";
    case ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL:
      if (event.value == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH) {
        return curve ? "the master does not use CURVE: drop --curve-server-key and "
                       "--curve-secret-key, or give the master its keys"
                     : "the master uses CURVE: give this worker --curve-server-key (the "
                       "master's public.key) and --curve-secret-key";
      }
      return describe_protocol_error(event.value);
    case ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL:
      // With CURVE, a master that cannot decrypt our HELLO just closes the connection.
      if (curve) {
        return "the CURVE handshake failed (" +
               std::string(zmq_strerror(static_cast<int>(event.value))) +
               "): is --curve-server-key the master's public.key?";
      }
      // Without: a CURVE master that reads our greeting first closes the connection before we
      // read its own (whose mechanism would say why), and we see a broken pipe. Which of the two
      // comes first is a race, which a busy machine tips this way nearly every time.
      if (event.value == EPIPE || event.value == ECONNRESET) {
        return "the master closed the connection during the handshake (" +
               std::string(zmq_strerror(static_cast<int>(event.value))) +
               "), as a master that uses CURVE does to a worker without keys: give this worker "
               "--curve-server-key (the master's public.key) and --curve-secret-key";
      }
      return {};
    default:
      return {};
  }
}

class WorkerSession {
 public:
  WorkerSession(const WorkerOptions& options, const std::atomic<bool>& stop, WorkerStats& stats)
      : options_(options),
        stop_(stop),
        stats_(stats),
        results_(context_, zmq::socket_type::pull),
        worker_id_(make_worker_id()) {
    results_.bind(kResultsEndpoint);
    pool_ = std::make_unique<EvaluationPool>(context_, kResultsEndpoint, options_.slots);
  }

  int run() {
    auto backoff = options_.backoff_initial;
    for (;;) {
      const SessionEnd end = connect_and_serve();
      switch (end) {
        case SessionEnd::kStopped:
        case SessionEnd::kShutdown:
          return 0;
        case SessionEnd::kRejected:
          return 1;
        case SessionEnd::kMasterLost:
        case SessionEnd::kRefused:
          break;
      }
      if (welcomed_once_) backoff = options_.backoff_initial;
      welcomed_once_ = false;
      spdlog::warn("master at {} {}; reconnecting in {:.0f} s", options_.connect_endpoint,
                   end == SessionEnd::kRefused ? "refused this worker" : "not answering",
                   Seconds(backoff).count());
      if (!sleep_unless_stopped(backoff)) {
        finish_after_stop(nullptr, Clock::duration::zero());
        return 0;
      }
      backoff = std::min(backoff * 2, options_.backoff_max);
    }
  }

 private:
  bool sleep_unless_stopped(std::chrono::milliseconds duration) {
    const auto until = Clock::now() + duration;
    while (Clock::now() < until) {
      if (stop_.load()) return false;
      forward_results(nullptr);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return !stop_.load();
  }

  void send(zmq::socket_t& dealer, v1::Envelope envelope) {
    const std::string bytes = encode_envelope(std::move(envelope));
    dealer.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
  }

  // Moves finished results to the master, or holds them while there is no welcomed connection.
  void forward_results(zmq::socket_t* dealer) {
    zmq::message_t message;
    while (results_.recv(message, zmq::recv_flags::dontwait)) {
      held_results_.emplace_back(message.to_string());
      ++stats_.tasks_done;
    }
    if (dealer == nullptr) return;
    std::size_t stale = 0;
    for (const auto& bytes : held_results_) {
      if (!given_on_this_connection(bytes)) {
        ++stale;
        continue;
      }
      dealer->send(zmq::buffer(bytes), zmq::send_flags::dontwait);
    }
    held_results_.clear();
    if (stale > 0) {
      stats_.stale_results += stale;
      spdlog::info(
          "dropped {} results of tasks given on a lost connection (the master has "
          "re-dispatched them)",
          stale);
    }
  }

  // A result of a task given on an earlier connection (it ran on while this worker was frozen or
  // cut off) would reach the master from this connection's identity, which was never given it:
  // the master would count it against this worker, up to quarantine. Its task was re-dispatched
  // when the old identity fell silent, so dropping it loses nothing.
  bool given_on_this_connection(const std::string& result_bytes) {
    const DecodedEnvelope decoded = decode_envelope(result_bytes);
    if (!decoded.envelope || !decoded.envelope->has_result()) return true;
    const v1::Result& r = decoded.envelope->result();
    return given_.erase({r.task_id(), r.attempt()}) > 0;
  }

  SessionEnd connect_and_serve() {
    // Tasks waiting for a config belong to the lost connection; the master re-dispatches them.
    waiting_for_config_.clear();
    requested_.clear();
    given_.clear();
    // A refusal belongs to the master that sent the config: the one met next (another build,
    // restarted) may send the same hash its own, matching config, so it is asked again.
    unavailable_.clear();
    zmq::socket_t dealer(context_, zmq::socket_type::dealer);
    configure_socket(dealer);
    // A fresh identity per connection: the master may still hold the previous one as registered.
    dealer.set(zmq::sockopt::routing_id, worker_id_ + "/" + std::to_string(++stats_.connections));
    if (options_.curve) make_curve_client(dealer, *options_.curve);
    SocketEventMonitor handshakes(context_, dealer, kHandshakeEvents);
    dealer.connect(options_.connect_endpoint);

    v1::Envelope hello;
    hello.mutable_hello()->set_worker_id(worker_id_);
    hello.mutable_hello()->set_build_version(kBuildVersion);
    hello.mutable_hello()->set_slots(static_cast<std::uint32_t>(options_.slots));
    send(dealer, hello);

    Seconds interval(1.0);
    unsigned liveness = 3;
    bool welcomed = false;
    auto last_heard = Clock::now();
    auto next_heartbeat = Clock::now() + interval;

    for (;;) {
      if (stop_.load()) {
        return finish_after_stop(welcomed ? &dealer : nullptr,
                                 std::chrono::duration_cast<Clock::duration>(interval));
      }
      const auto now = Clock::now();
      if (now - last_heard > interval * liveness) {
        const std::size_t dropped = pool_->drop_queued();
        if (dropped > 0)
          spdlog::info("dropped {} queued tasks; the master re-dispatches them", dropped);
        return SessionEnd::kMasterLost;
      }
      if (welcomed && now >= next_heartbeat) {
        v1::Envelope heartbeat;
        heartbeat.mutable_heartbeat();
        send(dealer, heartbeat);
        next_heartbeat = now + std::chrono::duration_cast<Clock::duration>(interval);
      }
      // Until the next heartbeat, or before a Welcome (which starts them) until the master is
      // given up for lost; at most 100 ms, to see a stop or a finished build. (next_heartbeat
      // does not move before a Welcome: once it had passed, the poll did not wait at all, and a
      // worker waiting for a master not up yet spun at 40 % of a core.)
      const auto wake =
          welcomed ? next_heartbeat
                   : last_heard + std::chrono::duration_cast<Clock::duration>(interval * liveness);
      const auto wait =
          std::chrono::duration_cast<std::chrono::milliseconds>(std::min<Clock::duration>(
              std::chrono::duration_cast<Clock::duration>(wake - Clock::now()),
              std::chrono::milliseconds(100)));
      std::array<zmq::pollitem_t, 2> items = {zmq::pollitem_t{dealer.handle(), 0, ZMQ_POLLIN, 0},
                                              zmq::pollitem_t{results_.handle(), 0, ZMQ_POLLIN, 0}};
      try {
        zmq::poll(items.data(), items.size(), std::max(wait, std::chrono::milliseconds(0)));
      } catch (const zmq::error_t& e) {
        if (e.num() == EINTR) continue;
        throw;
      }
      while (const auto event = handshakes.next()) {
        // Refused before a Welcome: close this connection (libzmq retries some refusals every
        // 100 ms and gives up on others for good) and back off. Once welcomed, a lost connection
        // is the heartbeats' business.
        const std::string why = handshake_refusal(*event, options_.curve.has_value());
        if (!welcomed && !why.empty()) {
          spdlog::error("master at {} refused the handshake: {}", options_.connect_endpoint, why);
          pool_->drop_queued();
          return SessionEnd::kRefused;
        }
      }
      collect_builds();
      if ((items[1].revents & ZMQ_POLLIN) || !held_results_.empty())
        forward_results(welcomed ? &dealer : nullptr);
      if (!(items[0].revents & ZMQ_POLLIN)) continue;

      zmq::message_t frame;
      while (dealer.recv(frame, zmq::recv_flags::dontwait)) {
        last_heard = Clock::now();
        if (frame.more()) {  // a longjump message is exactly one frame: drop the whole message
          std::size_t parts = 1;
          zmq::message_t part;
          while (frame.more() && dealer.recv(part, zmq::recv_flags::dontwait)) {
            ++parts;
            frame.move(part);
          }
          ++stats_.dropped_messages;
          spdlog::warn("dropped a message of {} frames from the master (expected 1)", parts);
          continue;
        }
        const DecodedEnvelope decoded = decode_envelope(frame.to_string_view());
        if (decoded.foreign_reject) {  // a master of another protocol version turned us away
          spdlog::error("master rejected this worker: {}", decoded.foreign_reject->reason());
          return SessionEnd::kRejected;
        }
        if (!decoded.envelope) {
          ++stats_.dropped_messages;
          spdlog::warn("dropped a message from the master: {}", decoded.error);
          continue;
        }
        const v1::Envelope& envelope = *decoded.envelope;
        switch (envelope.body_case()) {
          case v1::Envelope::kWelcome:
            if (const std::string why = unusable_welcome(envelope.welcome()); !why.empty()) {
              spdlog::error("master at {} sent a Welcome this worker cannot follow: {}",
                            options_.connect_endpoint, why);
              return SessionEnd::kRejected;
            }
            if (!welcomed) {
              welcomed = true;
              welcomed_once_ = true;
              interval = Seconds(envelope.welcome().heartbeat_interval_s());
              liveness = envelope.welcome().heartbeat_liveness();
              next_heartbeat = Clock::now();
              spdlog::info("joined master at {} as {} with {} slots", options_.connect_endpoint,
                           worker_id_, options_.slots);
              forward_results(&dealer);
            }
            break;
          case v1::Envelope::kReject:
            spdlog::error("master rejected this worker: {}", envelope.reject().reason());
            return SessionEnd::kRejected;
          case v1::Envelope::kHeartbeat:
            break;
          case v1::Envelope::kTask:
            on_task(dealer, envelope.task());
            break;
          case v1::Envelope::kConfigReply:
            on_config_reply(envelope.config_reply());
            break;
          case v1::Envelope::kShutdown:
            spdlog::info("master shut the run down: {}", envelope.shutdown().reason());
            return SessionEnd::kShutdown;
          default:
            ++stats_.dropped_messages;
            spdlog::warn("dropped an out-of-protocol message (body {}) from the master",
                         static_cast<int>(envelope.body_case()));
        }
      }
    }
  }

  void on_task(zmq::socket_t& dealer, const v1::Task& task) {
    given_.insert({task.task_id(), task.attempt()});
    const auto known = evaluators_.find(task.config_hash());
    if (known != evaluators_.end()) {
      pool_->submit({known->second, task});
      return;
    }
    if (const auto refused = unavailable_.find(task.config_hash()); refused != unavailable_.end()) {
      hold_unavailable(task, refused->second);
      return;
    }
    waiting_for_config_[task.config_hash()].push_back(task);
    if (requested_.insert(task.config_hash()).second) {
      v1::Envelope request;
      request.mutable_config_request()->set_config_hash(task.config_hash());
      send(dealer, request);
    }
  }

  void on_config_reply(const v1::ConfigReply& reply) {
    const std::string& hash = reply.config_hash();
    if (evaluators_.count(hash) != 0 || building_.count(hash) != 0 || retrying_.count(hash) != 0)
      return;
    // Only a config this connection asked for is built: each build settles a bed in a thread of
    // its own, which a master sending replies unasked could multiply without bound.
    if (requested_.count(hash) == 0) {
      spdlog::warn("dropped a ConfigReply for config {}, which this worker did not ask for",
                   hash.substr(0, 80));
      return;
    }
    try {
      RunConfig effective = make_effective(reply.config());
      if (const std::string here = config_hash(effective); here != hash) {
        refuse(hash, "the config the master sent hashes to " + here + " here, not to its hash " +
                         hash + " (another build of longjump?)");
        return;
      }
      start_build(hash, std::move(effective), Clock::duration::zero());
    } catch (const ConfigError& e) {
      refuse(hash, std::string("this worker cannot evaluate the config: ") + e.what());
    }
  }

  // Building an evaluator can take seconds (the long jump settles its sand bed): it runs off the
  // I/O thread, which must keep the heartbeats going. `last_wait` is the wait before this try
  // (zero for a first one), which a failure for want of resources doubles.
  void start_build(const std::string& hash, RunConfig effective, Clock::duration last_wait) {
    try {
      auto future = std::async(std::launch::async, [effective] {
        return std::shared_ptr<const Evaluator>(make_evaluator(effective));
      });
      building_.emplace(hash, Build{std::move(effective), std::move(future), last_wait});
    } catch (const std::system_error& e) {  // no thread for it (EAGAIN: processes or memory)
      retry_later(hash, std::move(effective), last_wait, e.what());
    }
  }

  // A build that failed for want of resources (no thread, no memory), not because of its
  // config: the tasks that wait for it keep waiting, and it is tried again after a wait that
  // doubles up to a minute. (Refusing the config for good, as for a ConfigError, would leave a
  // worker that was short of memory once unable to serve its run.) If it never succeeds, the
  // tasks' leases expire and the master gives them to other workers.
  void retry_later(const std::string& hash, RunConfig effective, Clock::duration last_wait,
                   const std::string& why) {
    const Clock::duration wait = std::min<Clock::duration>(
        last_wait == Clock::duration::zero() ? std::chrono::seconds(1) : 2 * last_wait,
        std::chrono::seconds(60));
    const auto waiting = waiting_for_config_.find(hash);
    spdlog::error(
        "config {}: building its evaluator failed for want of resources ({}); {} tasks wait; "
        "trying again in {:.0f} s",
        hash, why, waiting == waiting_for_config_.end() ? 0 : waiting->second.size(),
        std::chrono::duration<double>(wait).count());
    retrying_[hash] = Retry{std::move(effective), Clock::now() + wait, wait};
  }
  void start_due_retries() {
    const auto now = Clock::now();
    for (auto it = retrying_.begin(); it != retrying_.end();) {
      if (it->second.at > now) {
        ++it;
        continue;
      }
      const std::string hash = it->first;
      Retry retry = std::move(it->second);
      it = retrying_.erase(it);
      start_build(hash, std::move(retry.effective), retry.wait);
    }
  }

  // The config `hash` cannot be evaluated here: every task of it, waiting or to come, is answered
  // UNAVAILABLE with the reason, so that the master gives it to another worker at once instead of
  // waiting for its lease.
  void refuse(const std::string& hash, const std::string& why) {
    spdlog::error("config {}: {}; its tasks are answered UNAVAILABLE", hash, why);
    unavailable_[hash] = why;
    auto waiting = waiting_for_config_.extract(hash);
    if (waiting.empty()) return;
    for (const v1::Task& task : waiting.mapped()) hold_unavailable(task, why);
  }
  void hold_unavailable(const v1::Task& task, const std::string& why) {
    v1::Envelope envelope;
    v1::Result* result = envelope.mutable_result();
    result->set_task_id(task.task_id());
    result->set_attempt(task.attempt());
    result->set_status(v1::UNAVAILABLE);
    result->set_error(utf8_prefix(why, kMaxErrorTextBytes));  // the wire's size limit
    held_results_.push_back(encode_envelope(std::move(envelope)));
  }

  // Moves finished evaluator builds into the cache and starts the tasks that waited for them.
  void collect_builds() {
    for (auto it = building_.begin(); it != building_.end();) {
      if (it->second.evaluator.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
        ++it;
        continue;
      }
      const std::string hash = it->first;
      Build build = std::move(it->second);
      it = building_.erase(it);
      std::shared_ptr<const Evaluator> evaluator;
      try {
        evaluator = build.evaluator.get();
      } catch (const std::bad_alloc&) {
        retry_later(hash, std::move(build.effective), build.last_wait, "out of memory");
        continue;
      } catch (const std::system_error& e) {
        retry_later(hash, std::move(build.effective), build.last_wait, e.what());
        continue;
      } catch (const std::exception& e) {
        refuse(hash, std::string("this worker cannot evaluate the config: ") + e.what());
      }
      requested_.erase(hash);
      if (!evaluator) continue;
      auto waiting = waiting_for_config_.extract(hash);
      evaluators_[hash] = evaluator;
      if (waiting.empty()) continue;
      for (auto& task : waiting.mapped()) pool_->submit({evaluator, std::move(task)});
    }
    start_due_retries();
  }

  // Stop taking tasks, let the running ones finish, report them, and end.
  // Finishes the running evaluations and sends their results. Its heartbeats say it is stopping
  // (on a welcomed connection, every `interval`), so the master gives its tasks to others at once
  // and still takes these results; before, it heard nothing for as long as they ran, declared the
  // worker dead after its liveness, and dropped them as a stranger's. The last heartbeat, after
  // the last result, says none is still running, and the master forgets it.
  SessionEnd finish_after_stop(zmq::socket_t* dealer, Clock::duration interval) {
    const std::size_t dropped = pool_->drop_queued();
    spdlog::info("stopping: {} queued tasks dropped, waiting for {} running", dropped,
                 pool_->outstanding());
    const auto say_stopping = [&] {
      if (dealer == nullptr) return;
      v1::Envelope heartbeat;
      heartbeat.mutable_heartbeat()->set_stopping(true);
      heartbeat.mutable_heartbeat()->set_still_running(
          static_cast<std::uint32_t>(pool_->outstanding()));
      send(*dealer, heartbeat);
    };
    say_stopping();
    auto next_heartbeat = Clock::now() + interval;
    while (pool_->outstanding() > 0) {
      forward_results(dealer);
      if (Clock::now() >= next_heartbeat) {
        say_stopping();
        next_heartbeat = Clock::now() + interval;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::array<zmq::pollitem_t, 1> items = {zmq::pollitem_t{results_.handle(), 0, ZMQ_POLLIN, 0}};
    try {
      zmq::poll(items.data(), items.size(), std::chrono::milliseconds(50));
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;  // a second Ctrl-C: the results are forwarded all the same
    }
    forward_results(dealer);
    say_stopping();
    return SessionEnd::kStopped;
  }

  const WorkerOptions& options_;
  const std::atomic<bool>& stop_;
  WorkerStats& stats_;
  zmq::context_t context_;
  zmq::socket_t results_;
  std::unique_ptr<EvaluationPool> pool_;
  std::string worker_id_;
  bool welcomed_once_ = false;
  std::map<std::string, std::shared_ptr<const Evaluator>> evaluators_;
  std::map<std::string, std::vector<v1::Task>> waiting_for_config_;
  struct Build {
    RunConfig effective;  // kept to build it again after a failure for want of resources
    std::future<std::shared_ptr<const Evaluator>> evaluator;
    Clock::duration last_wait;
  };
  std::map<std::string, Build> building_;
  struct Retry {
    RunConfig effective;
    Clock::time_point at;
    Clock::duration wait;
  };
  std::map<std::string, Retry> retrying_;  // builds that failed for want of resources
  std::set<std::string> requested_;
  std::set<std::pair<std::uint64_t, std::uint32_t>> given_;  // (task, attempt) on this connection
  std::vector<std::string> held_results_;
  std::map<std::string, std::string> unavailable_;  // config hash -> why it cannot be evaluated
};

}  // namespace

int run_worker(const WorkerOptions& options, const std::atomic<bool>& stop, WorkerStats* stats) {
  WorkerStats local;
  WorkerSession session(options, stop, stats ? *stats : local);
  const int rc = session.run();
  return rc;
}

}  // namespace longjump
