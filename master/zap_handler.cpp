#include "master/zap_handler.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <zmq.h>

#include <array>

#include "common/curve_socket.hpp"

namespace longjump {
namespace {

using Clock = PeerLogBudget::Clock;

constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";  // RFC 27
constexpr auto kPollInterval = std::chrono::milliseconds(100);
// What the watch needs: connections accepted (their fd) and closed, and handshakes that failed
// on a protocol error (those refused by ZAP are logged when it is asked).
constexpr int kWatchedEvents =
    ZMQ_EVENT_ACCEPTED | ZMQ_EVENT_DISCONNECTED | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL;

// The peer's IP address, as libzmq puts it in a ZAP request; "" if the connection is gone.
std::string peer_address(int fd) {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) return {};
  std::array<char, INET6_ADDRSTRLEN> text{};
  const void* ip = nullptr;
  if (address.ss_family == AF_INET) {
    ip = &reinterpret_cast<const sockaddr_in*>(&address)->sin_addr;
  } else if (address.ss_family == AF_INET6) {
    ip = &reinterpret_cast<const sockaddr_in6*>(&address)->sin6_addr;
  } else {
    return "a local (ipc) peer";
  }
  if (::inet_ntop(address.ss_family, ip, text.data(), text.size()) == nullptr) return {};
  return text.data();
}

}  // namespace

ZapHandler::ZapHandler(zmq::context_t& context, zmq::socket_t& router,
                       const CurveServerSettings& settings)
    : zap_(context, zmq::socket_type::rep),
      allow_list_(settings.authorized_dir, settings.also_authorized) {
  zap_.set(zmq::sockopt::linger, 0);
  zap_.bind(kZapEndpoint);
  monitor_ = std::make_unique<SocketEventMonitor>(context, router, kWatchedEvents);
  make_curve_server(router, settings.keys);
  allow_list_.rescan(Clock::now());
  for (const auto& warning : allow_list_.take_warnings()) spdlog::warn("{}", warning);
  spdlog::info("CURVE: this endpoint is encrypted; {} worker keys are authorized in {}{}",
               allow_list_.directory_keys(), settings.authorized_dir.string(),
               settings.also_authorized.empty() ? "" : ", and the local workers' key");
  thread_ = std::thread([this] { run(); });
}

ZapHandler::~ZapHandler() {
  stop_ = true;
  thread_.join();
  log_summary(Clock::time_point::max());  // whatever the last window counted
  monitor_.reset();
}

void ZapHandler::run() {
  while (!stop_.load()) {
    try {
      std::array<zmq::pollitem_t, 2> items = {
          zmq::pollitem_t{zap_.handle(), 0, ZMQ_POLLIN, 0},
          zmq::pollitem_t{monitor_->socket().handle(), 0, ZMQ_POLLIN, 0}};
      zmq::poll(items.data(), items.size(), kPollInterval);
      const auto now = Clock::now();
      if (items[0].revents & ZMQ_POLLIN) answer(now);
      while (const auto event = monitor_->next()) on_event(*event);
      log_summary(now);
    } catch (const zmq::error_t& e) {
      if (e.num() == ETERM) return;  // the context is going: so is the master
      if (e.num() != EINTR) spdlog::error("ZAP handler: {}", e.what());
    } catch (const std::exception& e) {
      spdlog::error("ZAP handler: {}", e.what());
    }
  }
}

// RFC 27: a request is version "1.0", request id, domain, address, routing id, mechanism and
// the mechanism's credentials (for CURVE, the client's 32-byte public key).
void ZapHandler::answer(Clock::time_point now) {
  std::vector<zmq::message_t> frames;
  for (;;) {
    zmq::message_t frame;
    if (!zap_.recv(frame, zmq::recv_flags::dontwait)) break;
    const bool more = frame.more();
    frames.push_back(std::move(frame));
    if (!more) break;
  }
  if (frames.empty()) return;
  const auto text = [&](std::size_t i) {
    return i < frames.size() ? frames[i].to_string() : std::string();
  };
  const std::string request_id = text(1);
  if (frames.size() < 7 || text(0) != "1.0") {
    reply(request_id, "500", "malformed ZAP request", "");
    return;
  }
  const std::string address = text(3);
  if (text(5) != "CURVE" || frames[6].size() != 32) {
    reply(request_id, "400", "this endpoint accepts CURVE clients only", "");
    return;
  }
  std::array<char, kZ85KeyLength + 1> key{};
  zmq_z85_encode(key.data(), frames[6].data<std::uint8_t>(), 32);
  const auto authorised_by = allow_list_.find(key.data(), now);
  for (const auto& warning : allow_list_.take_warnings()) spdlog::warn("{}", warning);
  if (authorised_by) {
    reply(request_id, "200", "OK", *authorised_by);
    // The local workers' key is let in at every restart of one of them: not worth a line each.
    const bool local = allow_list_.in_memory(key.data());
    // One line a handshake (ZAP names the peer's address, not its port, and libzmq numbers
    // every request "1": nothing names the connection), up to the budget's 200 a minute.
    if (local || admissions_.admit(std::to_string(++admitted_), now)) {
      spdlog::log(local ? spdlog::level::debug : spdlog::level::info,
                  "CURVE: let in a worker at {} with key {} ({})", address, key.data(),
                  *authorised_by);
    }
    return;
  }
  reply(request_id, "400", "public key not authorized", "");
  refused("key " + std::string(key.data()),
          "refused a worker at " + address + ": its CURVE public key " + key.data() +
              " is not in --curve-authorized " + allow_list_.dir().string() + " (" +
              std::to_string(allow_list_.directory_keys()) + " keys there); it gets no task",
          now);
}

// RFC 27: version, request id, status code, status text, user id, metadata.
void ZapHandler::reply(const std::string& request_id, const char* status, const std::string& text,
                       const std::string& user_id) {
  for (const std::string& part :
       {std::string("1.0"), request_id, std::string(status), text, user_id}) {
    zap_.send(zmq::buffer(part), zmq::send_flags::sndmore);
  }
  zap_.send(zmq::message_t(), zmq::send_flags::none);
}

// A failed handshake is reported as: accepted (fd), failed (protocol error), disconnected (fd),
// in that order, by the one I/O thread; its address is read when the accept is seen. A connection
// that ended before that has none.
void ZapHandler::on_event(const SocketEvent& event) {
  switch (event.event) {
    case ZMQ_EVENT_ACCEPTED:
      peer_of_fd_[event.value] = peer_address(static_cast<int>(event.value));
      return;
    case ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL:
      failed_handshake_ = event.value;
      return;
    case ZMQ_EVENT_DISCONNECTED: {
      auto node = peer_of_fd_.extract(event.value);
      if (!failed_handshake_) return;
      const std::uint32_t code = *std::exchange(failed_handshake_, std::nullopt);
      const std::string address = node.empty() || node.mapped().empty()
                                      ? "an address libzmq did not report"
                                      : node.mapped();
      std::string why;
      if (code == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH) {
        why = "it connected to " + event.endpoint +
              " without CURVE (a worker needs --curve-server-key and --curve-secret-key here)";
      } else if (code == ZMQ_PROTOCOL_ERROR_ZMTP_CRYPTOGRAPHIC) {
        why =
            "its CURVE handshake could not be decrypted (its --curve-server-key is not this "
            "master's public key)";
      } else {
        why = "its handshake failed: " + describe_protocol_error(code);
      }
      refused("address " + address + " " + std::to_string(code),
              "refused a worker at " + address + ": " + why + "; it gets no task", Clock::now());
      return;
    }
    default:
      return;
  }
}

void ZapHandler::refused(const std::string& peer, const std::string& line, Clock::time_point now) {
  if (refusals_.admit(peer, now)) spdlog::warn("{}", line);
}

void ZapHandler::log_summary(Clock::time_point now) {
  if (const auto summary = refusals_.take_summary(now)) {
    spdlog::warn(
        "refused {} more worker handshakes from {} peers within {} s, not logged one by one",
        summary->events, summary->peers, summary->window.count());
  }
  if (const auto summary = admissions_.take_summary(now)) {
    spdlog::info("CURVE: let in {} more worker handshakes within {} s, not logged one by one",
                 summary->events, summary->window.count());
  }
}

}  // namespace longjump
