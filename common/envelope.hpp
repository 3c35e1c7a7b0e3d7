// Framing of the wire protocol: one protobuf Envelope per ZeroMQ frame (docs/design.md §5), plus the
// socket helpers both sides use.
//
// decode_envelope takes bytes and never throws: anything malformed, oversized, of another
// protocol version or without a body comes back as an error string, so the caller can count,
// log and drop it. It is the target of tests/fuzz/fuzz_envelope.cpp.
//
// Must never: keep state or block.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <zmq.hpp>

#include "longjump/v1/wire.pb.h"

namespace longjump {

/// The largest frame either side accepts. A Task is a few hundred bytes and a ConfigReply a few
/// kilobytes; anything much larger is garbage or an attack.
inline constexpr std::size_t kMaxFrameBytes = 4 * 1024 * 1024;

struct DecodedEnvelope {
  std::optional<v1::Envelope> envelope;  // set on success
  std::string error;                     // why not, otherwise
  bool wrong_version = false;            // it parsed, but speaks another protocol version
};

DecodedEnvelope decode_envelope(std::string_view bytes);

/// Serialises with the current protocol version stamped in.
std::string encode_envelope(v1::Envelope envelope);

/// Applies the options every longjump socket has: no linger on close, the frame size cap,
/// immediate connect reporting.
void configure_socket(zmq::socket_t& socket);

/// The identity a worker's DEALER is known by: printable, unique per process and connection.
std::string make_worker_id();

}  // namespace longjump
