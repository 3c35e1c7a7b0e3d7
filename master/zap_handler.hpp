// The master's ZAP handler (ZeroMQ RFC 27) and its watch on the ROUTER's handshakes (README
// "Security"). On a thread of its own it answers the CURVE server's question "may this client
// in?" from the allow-list (master/curve_allow_list), and it hears of the handshakes that fail
// before that question is asked: a worker without CURVE, or with the wrong --curve-server-key.
// Every refusal is logged at warn with the peer's address, and with its public key (Z85) when it
// has one, rate-limited (master/peer_log_budget). A refused peer never completes a handshake, so no
// message of it reaches the master service: it gets no task.
//
// Fail closed: libzmq lets a CURVE client in unasked when no handler is bound at
// inproc://zeromq.zap.01, so the handler's socket is bound in the constructor, before the ROUTER
// binds, and stays bound as long as this object lives, even if its thread stopped: unanswered
// requests leave handshakes waiting, and nobody gets in.
//
// Must never: let in a key the allow-list does not hold, or block the master's thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "common/socket_events.hpp"
#include "master/curve_allow_list.hpp"
#include "master/curve_server.hpp"
#include "master/peer_log_budget.hpp"

namespace longjump {

class ZapHandler {
 public:
  /// Makes `router` a CURVE server with `settings` and starts answering. Call it in the
  /// router's thread, before the router binds.
  ZapHandler(zmq::context_t& context, zmq::socket_t& router, const CurveServerSettings& settings);
  /// Stops the thread; call it in the router's thread while the router is still open.
  ~ZapHandler();
  ZapHandler(const ZapHandler&) = delete;
  ZapHandler& operator=(const ZapHandler&) = delete;

 private:
  void run();
  void answer(PeerLogBudget::Clock::time_point now);
  void reply(const std::string& request_id, const char* status, const std::string& text,
             const std::string& user_id);
  void on_event(const SocketEvent& event);
  void refused(const std::string& peer, const std::string& line,
               PeerLogBudget::Clock::time_point now);
  void log_summary(PeerLogBudget::Clock::time_point now);

  zmq::socket_t zap_;
  std::unique_ptr<SocketEventMonitor> monitor_;
  CurveAllowList allow_list_;
  PeerLogBudget refusals_;
  // "let in" lines: one for each handshake, up to 200 a minute; an authorised peer reconnecting
  // without end must not flood the log either.
  PeerLogBudget admissions_{std::chrono::seconds(60), 200};
  std::uint64_t admitted_ = 0;  // handshakes let in by a key of the directory
  std::map<std::uint32_t, std::string> peer_of_fd_;  // accepted connections: fd -> address
  std::optional<std::uint32_t> failed_handshake_;    // its protocol error, until its disconnect
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace longjump
