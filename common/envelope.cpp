#include "common/envelope.hpp"

#include <sodium.h>
#include <unistd.h>

#include <array>

#include "common/genome.hpp"

namespace longjump {

DecodedEnvelope decode_envelope(std::string_view bytes) {
  DecodedEnvelope out;
  if (bytes.size() > kMaxFrameBytes) {
    out.error = "frame of " + std::to_string(bytes.size()) + " bytes exceeds the limit of " +
                std::to_string(kMaxFrameBytes);
    return out;
  }
  v1::Envelope envelope;
  if (!envelope.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    out.error = "frame of " + std::to_string(bytes.size()) + " bytes is not a protobuf Envelope";
    return out;
  }
  if (envelope.protocol_version() != v1::PROTOCOL_VERSION_CURRENT) {
    out.error = "protocol version " + std::to_string(envelope.protocol_version()) +
                " (this build speaks " + std::to_string(v1::PROTOCOL_VERSION_CURRENT) + ")";
    out.wrong_version = true;
    return out;
  }
  if (envelope.body_case() == v1::Envelope::BODY_NOT_SET) {
    out.error = "envelope has no body";
    return out;
  }
  out.envelope = std::move(envelope);
  return out;
}

std::string encode_envelope(v1::Envelope envelope) {
  envelope.set_protocol_version(v1::PROTOCOL_VERSION_CURRENT);
  return envelope.SerializeAsString();
}

void configure_socket(zmq::socket_t& socket) {
  socket.set(zmq::sockopt::linger, 0);
  socket.set(zmq::sockopt::maxmsgsize, static_cast<int64_t>(kMaxFrameBytes));
}

std::string make_worker_id() {
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) != 0) host[0] = '\0';
  std::array<unsigned char, 6> random{};
  randombytes_buf(random.data(), random.size());
  return std::string(host.data()) + ":" + std::to_string(getpid()) + ":" +
         to_hex(std::string_view(reinterpret_cast<const char*>(random.data()), random.size()));
}

}  // namespace longjump
